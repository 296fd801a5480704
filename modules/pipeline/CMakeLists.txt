# pipeline: see DESIGN.md
