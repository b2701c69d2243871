# Module cad: OpenCASCADE B-rep solids and STEP export (OCCT kept inside).
