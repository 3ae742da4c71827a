# Command-line tools (restart inspection, conversion) are added here as they are written.
