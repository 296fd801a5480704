# ui: see DESIGN.md
