"""Step 6 of the method: the paper's measures of a design and report.json."""
