# training: see DESIGN.md
