// tests/compute/pc/monte_carlo_test.cpp: PLACEHOLDER until written.
