# fec: see DESIGN.md
