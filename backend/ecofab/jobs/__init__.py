"""The job system: tools register job kinds; the web app submits, workers run, the SQL table records.

huey carries job ids from the web process to the workers; the ``jobs`` table is the record of
truth (status, progress, result, heartbeat), because huey forgets a task once a worker has taken
it, and a worker that dies would lose it without trace.
"""
