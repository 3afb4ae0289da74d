"""The TR language: a TeleoR-compatible multi-tasking teleo-reactive interpreter."""
