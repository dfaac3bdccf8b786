"""Environments: mode registry, beam builder, scenes, the one BeamEnv class."""
