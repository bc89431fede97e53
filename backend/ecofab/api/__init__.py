"""Shared HTTP plumbing: problem+json errors, uploads, OpenAPI, and the routes every tool shares."""
