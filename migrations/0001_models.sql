-- Every committed version of every model. A row is never updated: a version is
-- immutable once committed (readers on any replica see it whole or not at all).
CREATE TABLE model_versions (
    id           text        NOT NULL,
    version      bigint      NOT NULL CHECK (version > 0),
    -- Commit order over all models; unique forever, so that a replica tells a model
    -- deleted and trained again apart from the one it holds.
    seq          bigserial   NOT NULL UNIQUE,
    created_at   text        NOT NULL,
    committed_at timestamptz NOT NULL DEFAULT now(),
    checksum     text        NOT NULL,
    bytes        bytea       NOT NULL,
    summary      jsonb       NOT NULL,
    PRIMARY KEY (id, version)
);
