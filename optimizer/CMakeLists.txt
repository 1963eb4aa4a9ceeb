# The NLopt outer loop lands with the optimizer issue.
