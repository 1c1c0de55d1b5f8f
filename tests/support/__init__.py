"""Test-only code: scipy references of the compiled roll kernels, the monitor's synthetic
records and their evaluation, and the browser tests' set-up (browser.py). Tests, benchmarks and
validation scripts import it; the package does not."""
