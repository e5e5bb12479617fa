"""Generated modules and IDL of the controller interfaces."""
