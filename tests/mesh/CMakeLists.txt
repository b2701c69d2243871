# Tests of module mesh.
