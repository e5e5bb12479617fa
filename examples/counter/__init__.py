"""A counter object: its IDL, the module the compiler generates, the object, a deployment."""
