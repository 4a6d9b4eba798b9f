"""The paper's experiments: Table 3, Figure 9, finer mappings (numerical) and Figure 8 (physical trials)."""
