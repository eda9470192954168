//! Library models matching `pydy.models`.
