"""Learners: critics and actors."""
