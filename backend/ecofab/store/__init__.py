"""Storage: the SQL database (jobs, blobs, workers) and the content-addressed blob store."""
