"""Step 6 of the method: the assembly plans, each garment's sewing lines and seams, and the connectors that switch between the two garments."""
