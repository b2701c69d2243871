# Tests of module cad.
