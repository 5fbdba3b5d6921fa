"""Graph and scenario files: loading, validation, Laplacian, topology generators."""
