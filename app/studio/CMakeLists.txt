# facemap-studio: issue 5
