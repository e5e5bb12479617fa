"""IDL interfaces and the modules generated from them."""
