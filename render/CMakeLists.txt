# The renderer (issue 6) depends on sv::core only; no OpenCASCADE here.
