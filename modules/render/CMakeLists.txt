# render: see DESIGN.md
