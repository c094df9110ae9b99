"""Pieces shared by two or more emloco stages."""
