"""What both directions of the design share: array geometry, scalar searches, the
pinned elastica of one ribbon (MODEL.md section 2), Newton's method on constrained
minimizations, and work in a forked child process."""
