"""The report's renderers: one module per output format (HTML, LaTeX, Markdown, terminal text), each turning a Derivation into text."""
