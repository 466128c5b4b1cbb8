"""Training runs its many small matrix products on one BLAS thread.

With several BLAS threads on a shared machine, products of (K, N) x (N, 49) matrices can
run a hundred times slower (threads spinning for busy cores). threadpoolctl is used when it
is installed (it comes with scikit-learn); without it this is a no-op.
"""

import contextlib


def single_blas_thread():
    """Context manager limiting BLAS/OpenMP pools to one thread, if threadpoolctl is available."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(1)
