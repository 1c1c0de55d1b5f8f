"""Test-only code: scipy references of the compiled roll kernels and the monitor's synthetic
records and their evaluation. Tests, benchmarks and validation scripts import it; the package
does not."""
