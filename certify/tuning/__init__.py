"""Choice of the "auto" design parameters (epsilon, nu, lambda, sigma, M_sigma)."""
