"""Trials run through the player loop: ping, the walk (scripted or omnidirectional), the get-up."""
