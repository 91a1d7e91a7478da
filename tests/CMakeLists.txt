# Tests: one Catch2 binary per library, plus command-line and independent-tool checks.
