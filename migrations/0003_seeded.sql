-- Ids of models imported from a replica's models folder (the image's bundled models).
-- A seed is imported once per id, ever: a model the users deleted stays deleted when a
-- replica restarts with the same folder.
CREATE TABLE seeded_models (
    id        text        PRIMARY KEY,
    seeded_at timestamptz NOT NULL DEFAULT now()
);
