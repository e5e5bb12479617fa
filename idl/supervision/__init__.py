"""Generated modules and IDL of the supervision interfaces."""
