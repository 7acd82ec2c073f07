"""The compiled kernels' floor: numba's decorator and thread pool, and where the cache lives."""
