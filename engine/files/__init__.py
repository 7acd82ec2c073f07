"""Files the engine reads and writes: versioned JSON, design files, output paths checked first."""
