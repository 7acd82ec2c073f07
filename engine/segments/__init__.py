"""Step 2 of the method: candidate segments (connected patch groups), flattened and scored."""
