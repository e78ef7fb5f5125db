-- Background jobs shared by every replica. The request is kept as it arrived so that
-- whichever replica takes the job runs exactly what the submitting one validated.
CREATE TABLE jobs (
    id               text             PRIMARY KEY,
    seq              bigserial        NOT NULL UNIQUE,
    kind             text             NOT NULL,
    status           text             NOT NULL
        CHECK (status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
    progress         double precision NOT NULL DEFAULT 0,
    created_at       timestamptz      NOT NULL DEFAULT now(),
    method           text             NOT NULL,
    target           text             NOT NULL,
    content_type     text,
    body             bytea            NOT NULL,
    owner            text,
    heartbeat_at     timestamptz,
    finished_at      timestamptz,
    cancel_requested boolean          NOT NULL DEFAULT false,
    result           jsonb,
    problem          jsonb
);
CREATE INDEX jobs_queued ON jobs (seq) WHERE status = 'queued';
CREATE INDEX jobs_running ON jobs (heartbeat_at) WHERE status = 'running';
CREATE INDEX jobs_finished ON jobs (finished_at) WHERE finished_at IS NOT NULL;
