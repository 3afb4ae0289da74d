"""Worked examples of the formalism, small enough to read in one sitting."""
