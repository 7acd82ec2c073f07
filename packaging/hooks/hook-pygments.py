# The stock hook collects every pygments lexer, formatter and style (~330 modules) because
# pygments loads them by name. reconfig never highlights code: superqt imports pygments
# only for a syntax-highlighting widget the application does not use. Only the modules
# imported at start-up (found by the import scan) are bundled.
hiddenimports = []
