# Running mean/variance of a vector quantity (parallel-merge update, population variance).
float64[] mean     # running mean, one entry per component [unit of the quantity]
float64[] var      # running variance, one entry per component [unit^2]
float64 count      # number of samples merged so far (starts at 1e-4) [-]
