"""What both directions of the design share: array geometry, scalar searches, the
pinned elastica of one ribbon (MODEL.md section 2), Newton's method on constrained
minimizations, work in a forked child process, and the stops (SIGINT, SIGTERM, SIGHUP)
raised where the work can be left."""
