"""What the tailor sews: each garment's sewing line on every panel (lines), the seams
along those lines with their two lengths and named ends (seams), the passmarks that make
the two sides meet (notches), the check that they meet on the garment (meet) and the
figures for the report (measures). engine.assembly.plan puts them together per garment."""
