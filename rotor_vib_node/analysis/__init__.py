"""Analyses: linear rotordynamics of the model, and (later) offline analysis of recorded bags."""
