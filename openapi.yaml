openapi: 3.1.0
info:
  title: aeroelm
  description: 'Extreme-learning-machine models of the self-excited aerodynamic loads of bridge decks: training from forced-oscillation records, forces under arbitrary motion, Scanlan flutter derivatives and flutter. SI units, radians, Scanlan signs (h and lift positive downward, pitch and moment positive nose-up). Errors are RFC 9457 problem details. Train, model deletion and job cancellation need `Authorization: Bearer <token>` when the server has a token. Synchronous analyses are bounded by the server''s analysis timeout (504 past it, the work is cancelled); `Prefer: respond-async` runs trainings and flutter searches as jobs, which are not bounded. A wrong method on a route is 405 with Allow; a request body that stalls longer than the server''s client timeout is 408; one over the body limit is 413 (answered at once to `Expect: 100-continue`).'
  license:
    name: MIT
    identifier: MIT
  version: 0.1.0
paths:
  /:
    get:
      tags:
      - page
      summary: 'The browser page: models, training with progress, derivative and flutter plots.'
      operationId: page
      responses:
        '200':
          description: The page
          content:
            text/html:
              schema:
                type: string
  /compare:
    post:
      tags:
      - analysis
      summary: Kavrakov-Kareem-Morgenthal comparison metrics of two time histories.
      operationId: compare
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/CompareRequest'
        required: true
      responses:
        '200':
          description: 'Metrics (JSON; with Accept: image/svg+xml an SVG plot of both histories with the metric values)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Metrics'
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /flutter:
    post:
      tags:
      - flutter
      summary: |-
        Flutter on a stored model (`model`) or on a derivative table (`section` +
        `derivatives`, frequency domain), of a 2-DOF section or a whole bridge.
      operationId: flutter
      parameters:
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      - name: Prefer
        in: header
        description: '`respond-async` runs it as a job (202 + Location: /jobs/{id})'
        required: false
        schema:
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FlutterRequest'
        required: true
      responses:
        '200':
          description: 'Result (the diagram as CSV with Accept: text/csv; with Accept: image/svg+xml a plot: V-f / V-g of the diagram, or the search''s growth rates and frequencies, U_cr marked and its interval shaded)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FlutterResponse'
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        '202':
          description: Running as a job
          headers:
            Location:
              schema:
                type: string
              description: /jobs/{id}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /health/live:
    get:
      tags:
      - health
      summary: Liveness.
      operationId: live
      responses:
        '200':
          description: The process is alive
  /health/ready:
    get:
      tags:
      - health
      summary: |-
        Readiness: 503 before the store is loaded, while draining, and while the database
        (when there is one) does not answer, with the reason.
      operationId: ready
      responses:
        '200':
          description: Ready
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '503':
          description: Not ready
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
  /jobs:
    get:
      tags:
      - jobs
      summary: Recent jobs, newest first.
      operationId: list_jobs
      responses:
        '200':
          description: Jobs
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobList'
        '503':
          $ref: '#/components/responses/Problem'
  /jobs/{id}:
    get:
      tags:
      - jobs
      summary: One job.
      operationId: get_job
      parameters:
      - name: id
        in: path
        description: Job id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: Job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '404':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
    delete:
      tags:
      - jobs
      summary: Cancel a job (needs the bearer token when the server has one).
      operationId: cancel_job
      parameters:
      - name: id
        in: path
        description: Job id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: Cancellation requested
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '401':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
      security:
      - bearer: []
      - {}
  /metrics:
    get:
      tags:
      - health
      summary: Prometheus metrics.
      operationId: metrics
      responses:
        '200':
          description: Exposition text
          content:
            text/plain:
              schema:
                type: string
  /models:
    get:
      tags:
      - models
      summary: All models.
      operationId: list_models
      responses:
        '200':
          description: Model summaries, by id
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelList'
  /models/{id}:
    get:
      tags:
      - models
      summary: One model.
      operationId: get_model
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      responses:
        '200':
          description: Summary
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelSummary'
        '404':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
    delete:
      tags:
      - models
      summary: Delete a model (needs the bearer token when the server has one).
      operationId: delete_model
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      responses:
        '204':
          description: Deleted
        '401':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
      security:
      - bearer: []
      - {}
  /models/{id}/derivatives:
    post:
      tags:
      - analysis
      summary: Scanlan's flutter derivatives H1*..A4* extracted from the model.
      operationId: model_derivatives
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/DerivativesRequest'
        required: true
      responses:
        '200':
          description: 'Derivative table (JSON; CSV with Accept: text/csv; an SVG plot of the eight derivatives with their bands with Accept: image/svg+xml)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DerivativesResponse'
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/flutter:
    post:
      tags:
      - flutter
      summary: Critical flutter wind speed of the model on a 2-DOF structure or a whole bridge.
      operationId: model_flutter
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      - name: Prefer
        in: header
        description: '`respond-async` runs it as a job (202 + Location: /jobs/{id})'
        required: false
        schema:
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ModelFlutterRequest'
        required: true
      responses:
        '200':
          description: 'Result (the diagram as CSV with Accept: text/csv; with Accept: image/svg+xml a plot: V-f / V-g of the diagram, or the search''s growth rates and frequencies, U_cr marked and its interval shaded)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FlutterResponse'
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        '202':
          description: Running as a job
          headers:
            Location:
              schema:
                type: string
              description: /jobs/{id}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/harmonics:
    post:
      tags:
      - analysis
      summary: |-
        Harmonics 1..n of a forced record's C_L and C_M, of the model's prediction for it and
        of Scanlan's linear model (the model's derivatives at the record's v_r and amplitude),
        with the seven comparison metrics of both against the record.
      operationId: model_harmonics
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/HarmonicsRequest'
        required: true
      responses:
        '200':
          description: 'Comparison (JSON; with Accept: image/svg+xml the three force histories and harmonic amplitudes)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HarmonicsResponse'
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/limit-cycles:
    post:
      tags:
      - flutter
      summary: 'The bifurcation diagram: steady amplitudes against wind speed (a response per speed).'
      operationId: model_limit_cycles
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      - name: Prefer
        in: header
        description: '`respond-async` runs it as a job with progress (202 + Location: /jobs/{id})'
        required: false
        schema:
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/LimitCyclesRequest'
        required: true
      responses:
        '200':
          description: 'One row per speed (JSON; with Accept: image/svg+xml the diagram)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/LimitCyclesResponse'
            image/svg+xml:
              schema:
                type: string
        '202':
          description: Running as a job
          headers:
            Location:
              schema:
                type: string
              description: /jobs/{id}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/predict:
    post:
      tags:
      - analysis
      summary: Forces for motion histories.
      operationId: predict
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PredictionRequest'
        required: true
      responses:
        '200':
          description: 'Forces (JSON; with Accept: image/svg+xml a plot of the motions and the predicted C_L and C_M with their components against time)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Prediction'
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/response:
    post:
      tags:
      - flutter
      summary: |-
        The section's response history at one wind speed under the model's forces, and the
        limit cycle it settles on.
      operationId: model_response
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      - name: Prefer
        in: header
        description: '`respond-async` runs it as a job (202 + Location: /jobs/{id})'
        required: false
        schema:
          type:
          - string
          - 'null'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ResponseRequest'
        required: true
      responses:
        '200':
          description: 'History (JSON; with Accept: image/svg+xml a plot of heave, pitch, lift and moment against time, the limit-cycle envelope marked)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ResponseDto'
            image/svg+xml:
              schema:
                type: string
        '202':
          description: Running as a job
          headers:
            Location:
              schema:
                type: string
              description: /jobs/{id}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
  /models/{id}/selection.svg:
    get:
      tags:
      - models
      summary: The selection's validation error over neurons x lambda, the choice marked (SVG).
      operationId: selection_plot
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: version
        in: query
        description: A committed version (`GET /models/{id}/versions`); the latest when absent.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 1
      responses:
        '200':
          description: Validation MSE against lambda, a line per neuron count, per motion and target
          content:
            image/svg+xml:
              schema:
                type: string
        '404':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
  /models/{id}/train:
    post:
      tags:
      - models
      summary: |-
        Train (or retrain, as version + 1) a section model from a JSON body, or from a CSV
        body (one row per sample) with the section and options as query parameters.
      operationId: train_model
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      - name: Prefer
        in: header
        description: '`respond-async` runs it as a job (202 + Location: /jobs/{id})'
        required: false
        schema:
          type:
          - string
          - 'null'
      - name: width
        in: query
        description: Chord width B (m); required with a CSV body.
        required: false
        schema:
          type: number
          format: double
      - name: air_density
        in: query
        description: Air density rho (kg/m^3); required with a CSV body.
        required: false
        schema:
          type: number
          format: double
      - name: neurons
        in: query
        description: Hidden neurons (1..=5000) or `auto`.
        required: false
        schema:
          type: string
      - name: regularization
        in: query
        description: Tikhonov lambda (>= 0) or `auto`.
        required: false
        schema:
          type: string
      - name: seed
        in: query
        description: Seed of the hidden layer.
        required: false
        schema:
          type: integer
          format: int64
          minimum: 0
      - name: folds
        in: query
        description: Cross-validation folds.
        required: false
        schema:
          type: integer
          minimum: 0
      - name: points_per_cycle
        in: query
        description: Points per cycle N_tp to keep.
        required: false
        schema:
          type: integer
          minimum: 0
      - name: cycles
        in: query
        description: Cycles N_c to keep.
        required: false
        schema:
          type: integer
          minimum: 0
      - name: skip_cycles
        in: query
        description: Cycles to skip at the start.
        required: false
        schema:
          type: integer
          minimum: 0
      - name: ensemble
        in: query
        description: Networks per motion differing by seed (1..=32).
        required: false
        schema:
          type: integer
          minimum: 0
      - name: form
        in: query
        description: '`superposed` or `coupled` (default coupled when any record is coupled).'
        required: false
        schema:
          $ref: '#/components/schemas/ModelForm'
      - name: features
        in: query
        description: |-
          `plain` (default) or `homogeneous` hidden features (see the JSON body's
          `training.features`).
        required: false
        schema:
          $ref: '#/components/schemas/HiddenFeatures'
      - name: selection_criterion
        in: query
        description: |-
          What the selection minimises: `both` (default), `forces` or `derivatives` (see
          the JSON body's `training.selection_criterion`).
        required: false
        schema:
          $ref: '#/components/schemas/SelectionCriterion'
      - name: lag_poles
        in: query
        description: |-
          Lag-state poles, comma-separated (see the JSON body's `training.lag_poles`);
          empty for none.
        required: false
        schema:
          type: string
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/TrainRequest'
          text/csv:
            schema:
              type: string
            example: |
              record,motion,wind_speed,time,displacement,lift,moment
              r1,heave,40,0,0,0,0
        required: true
      responses:
        '201':
          description: Trained
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelSummary'
        '202':
          description: Running as a job
          headers:
            Location:
              schema:
                type: string
              description: /jobs/{id}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '400':
          $ref: '#/components/responses/Problem'
        '401':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
      security:
      - bearer: []
      - {}
  /models/{id}/versions:
    get:
      tags:
      - models
      summary: Every committed version of a model, oldest first.
      operationId: model_versions
      parameters:
      - name: id
        in: path
        description: Model id.
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
      responses:
        '200':
          description: Versions
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelVersions'
        '404':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Problem'
  /openapi.yaml:
    get:
      tags:
      - health
      summary: This contract (generated from the code).
      operationId: openapi
      responses:
        '200':
          description: OpenAPI YAML
          content:
            application/yaml:
              schema:
                type: object
  /reference/flat-plate/derivatives:
    post:
      tags:
      - reference
      summary: Theodorsen's flat-plate derivatives.
      operationId: flat_plate_derivatives
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FlatPlateDerivativesRequest'
        required: true
      responses:
        '200':
          description: 'Derivative table (JSON, or CSV with Accept: text/csv)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DerivativesResponse'
            text/csv:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
  /reference/flat-plate/records:
    post:
      tags:
      - reference
      summary: 'Generated flat-plate (Theodorsen) records: a train body ready to POST.'
      operationId: flat_plate_records
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FlatPlateRecordsRequest'
        required: true
      responses:
        '200':
          description: Train body
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GeneratedRecords'
        '400':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
  /reference/nonlinear-plate/records:
    post:
      tags:
      - reference
      summary: |-
        Generated records of the non-linear reference section (the Jones-Wagner flat plate
        whose circulatory input saturates at a_s): a train body ready to POST.
      operationId: nonlinear_plate_records
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/NonlinearPlateRecordsRequest'
        required: true
      responses:
        '200':
          description: Train body
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GeneratedRecords'
        '400':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '504':
          $ref: '#/components/responses/Problem'
components:
  schemas:
    AmplitudeFlutter:
      type: object
      description: U_cr of the model's derivatives at one pitch amplitude.
      required:
      - pitch_amplitude
      properties:
        critical_wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: U_cr (m/s), null when no flutter in range.
        critical_wind_speed_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            U_cr's interval `[low, high]` (m/s) from the derivatives' 90 % bands at this
            amplitude; null without bands, or when within them the section may not flutter
            in the range.
        pitch_amplitude:
          type: number
          format: double
          description: Pitch amplitude (rad).
    AmplitudeTable:
      allOf:
      - $ref: '#/components/schemas/DerivativeTable'
        description: The table, flattened.
      - type: object
        required:
        - heave_amplitude
        - pitch_amplitude
        - fit_r2
        properties:
          bands:
            oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/DerivativeBands'
              description: 90 % bands at this amplitude, when the model has them.
          fit_r2:
            $ref: '#/components/schemas/FitR2'
            description: Fit quality.
          heave_amplitude:
            type: number
            format: double
            description: Heave amplitude used (m).
          pitch_amplitude:
            type: number
            format: double
            description: Pitch amplitude used (rad).
      description: The derivatives at one amplitude pair.
    Amplitudes:
      type: object
      description: One amplitude pair; a missing one is the model's reference amplitude of that motion.
      properties:
        heave:
          type:
          - number
          - 'null'
          format: double
          description: Heave amplitude (m), in [1e-6 B, B].
        pitch:
          type:
          - number
          - 'null'
          format: double
          description: Pitch amplitude (rad), in [1e-6, 0.5].
      additionalProperties: false
    AutoOr_f64:
      oneOf:
      - type: number
        format: double
      - $ref: '#/components/schemas/AutoWord'
        description: 'The word "auto": chosen by cross-validation.'
      description: '`int | "auto"` and `number | "auto"`.'
    AutoOr_u64:
      oneOf:
      - type: integer
        format: int64
        minimum: 0
      - $ref: '#/components/schemas/AutoWord'
        description: 'The word "auto": chosen by cross-validation.'
      description: '`int | "auto"` and `number | "auto"`.'
    AutoWord:
      type: string
      description: The only accepted word.
      enum:
      - auto
    Band:
      type: object
      description: 'One derivative''s band: lower and upper limits, row by row with the table.'
      required:
      - lower
      - upper
      properties:
        lower:
          type: array
          items:
            type: number
            format: double
          description: Lower limits.
        upper:
          type: array
          items:
            type: number
            format: double
          description: Upper limits.
      additionalProperties: false
    BandSummary:
      type: object
      description: How the derivative bands were calibrated (see `POST /models/{id}/derivatives`).
      required:
      - level
      - held_out_groups
      - conformal
      - relative_half_width
      - by_amplitude
      properties:
        by_amplitude:
          type: array
          items:
            $ref: '#/components/schemas/BandWidthsAt'
          description: |-
            The same at each amplitude the bands are calibrated at: the lowest, the reference and
            the highest trained ones of both motions (a band asked between two comes from
            them); empty for a model stored before they were (its bands are scaled from the
            reference's).
        conformal:
          type: boolean
          description: |-
            Whether both motions had enough groups for the conformal guarantee (else each
            band is the largest held-out error).
        held_out_groups:
          $ref: '#/components/schemas/Rows'
          description: Record groups (reduced velocities) held out per motion.
        level:
          type: number
          format: double
          description: Nominal coverage (0.9).
        relative_half_width:
          $ref: '#/components/schemas/DerivativeWidths'
          description: |-
            Each derivative's half-width relative to its component's transfer-function
            magnitude (C_Lh: H1 and H4, C_Mh: A1 and A4, C_La: H2 and H3, C_Ma: A2 and A3), at
            the reference amplitudes. With 9 or more held-out groups a band follows the
            reduced velocity (1.2x the largest of the model's own three scores between its
            records nearest it, never above the held-out quantile), and this is its width where
            those scores are at their 90 % quantile; with fewer it is one width over the
            middle 70 % of the trained reduced velocities, and a component's two coefficients
            share it. Towards the ends of the range every band widens, to 2x at the ends (1.5x for
            one width).
    BandWidthsAt:
      type: object
      description: The bands' relative half-widths calibrated at one amplitude pair.
      required:
      - heave_amplitude
      - pitch_amplitude
      - relative_half_width
      properties:
        heave_amplitude:
          type: number
          format: double
          description: Heave amplitude (m).
        pitch_amplitude:
          type: number
          format: double
          description: Pitch amplitude (rad).
        relative_half_width:
          $ref: '#/components/schemas/DerivativeWidths'
          description: As [`BandSummary::relative_half_width`], at these amplitudes.
    CompareRequest:
      type: object
      description: '`POST /compare`.'
      required:
      - reference
      - candidate
      - dt
      properties:
        candidate:
          type: array
          items:
            type: number
          minItems: 16
        dt:
          type: number
          description: Sampling interval dt (s)
          maximum: 1000
          minimum: 1e-9
        phase_time_scale:
          type:
          - number
          - 'null'
          format: double
          description: 'T_phase (s) of the phase metric; default: the reference''s dominant period.'
        reference:
          type: array
          items:
            type: number
          minItems: 16
      additionalProperties: false
    ComponentHistories:
      type: object
      description: The four components.
      required:
      - cl_h
      - cm_h
      - cl_a
      - cm_a
      properties:
        cl_a:
          type: array
          items:
            type: number
            format: double
          description: C_L from pitch.
        cl_h:
          type: array
          items:
            type: number
            format: double
          description: C_L from heave.
        cm_a:
          type: array
          items:
            type: number
            format: double
          description: C_M from pitch.
        cm_h:
          type: array
          items:
            type: number
            format: double
          description: C_M from heave.
    ComponentSummaries:
      type: object
      description: The four components.
      required:
      - cl_h
      - cm_h
      - cl_a
      - cm_a
      properties:
        cl_a:
          $ref: '#/components/schemas/ComponentSummary'
          description: C_L from pitch.
        cl_h:
          $ref: '#/components/schemas/ComponentSummary'
          description: C_L from heave.
        cm_a:
          $ref: '#/components/schemas/ComponentSummary'
          description: C_M from pitch.
        cm_h:
          $ref: '#/components/schemas/ComponentSummary'
          description: C_M from heave.
    ComponentSummary:
      type: object
      description: One component (target) of a motion model.
      required:
      - neurons
      - regularization
      - members
      properties:
        members:
          type: array
          items:
            $ref: '#/components/schemas/MemberFit'
          description: Every ensemble member's neurons and lambda, the first member's first.
        neurons:
          type: integer
          description: Hidden neurons of the first member.
          minimum: 0
        regularization:
          type: number
          format: double
          description: |-
            Tikhonov lambda of the first member: the selection's, times sqrt(rows / selection
            rows) when the selection saw thinned rows (the same regularisation per row;
            `selection` shows the chosen cell).
        validation_mse:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Mean validation MSE of the standardised target at the chosen cell (absent when
            not cross-validated).
    DerivativeBands:
      type: object
      description: The 90 % bands of the eight derivatives, calibrated on held-out record groups.
      required:
      - H1
      - H2
      - H3
      - H4
      - A1
      - A2
      - A3
      - A4
      properties:
        A1:
          $ref: '#/components/schemas/Band'
        A2:
          $ref: '#/components/schemas/Band'
        A3:
          $ref: '#/components/schemas/Band'
        A4:
          $ref: '#/components/schemas/Band'
        H1:
          $ref: '#/components/schemas/Band'
        H2:
          $ref: '#/components/schemas/Band'
        H3:
          $ref: '#/components/schemas/Band'
        H4:
          $ref: '#/components/schemas/Band'
    DerivativeTable:
      type: object
      description: |-
        Scanlan's derivatives H1*..A4* against reduced velocity (K = 2 pi / v_r), as answered
        (requests take [`super::DerivativeTableInput`], any of the eighteen).
      required:
      - reduced_velocity
      - H1
      - H2
      - H3
      - H4
      - A1
      - A2
      - A3
      - A4
      properties:
        A1:
          type: array
          items:
            type: number
            format: double
          description: A1*.
        A2:
          type: array
          items:
            type: number
            format: double
          description: A2*.
        A3:
          type: array
          items:
            type: number
            format: double
          description: A3*.
        A4:
          type: array
          items:
            type: number
            format: double
          description: A4*.
        H1:
          type: array
          items:
            type: number
            format: double
          description: H1*.
        H2:
          type: array
          items:
            type: number
            format: double
          description: H2*.
        H3:
          type: array
          items:
            type: number
            format: double
          description: H3*.
        H4:
          type: array
          items:
            type: number
            format: double
          description: H4*.
        reduced_velocity:
          type: array
          items:
            type: number
            format: double
          description: v_r = U / (f B).
    DerivativeTableInput:
      type: object
      description: |-
        A table of any of Scanlan's eighteen derivatives against reduced velocity (K = 2 pi /
        v_r); a missing derivative is zero.
      required:
      - reduced_velocity
      properties:
        A1:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        A2:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        A3:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        A4:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        A5:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        A6:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H1:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H2:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H3:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H4:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H5:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        H6:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P1:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P2:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P3:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P4:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P5:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        P6:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
        bands:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/TableBands'
            description: |-
              Bands of the derivatives, as a model's `/derivatives` answers them for H1..A4
              (`{"H1": {"lower": [...], "upper": [...]}, ...}`; a missing one has no width): the
              flutter answer (a 2-DOF section, a diagram or a bridge) then has
              `critical_wind_speed_interval`, `flutter_frequency_interval` and
              `divergence_wind_speed_interval` from them. On a bridge each table's errors move
              on its own, a stored model's on every section that reads it, and the lateral
              derivatives' bands (H5, H6, A5, A6, P1..P6; a model has none) move too.
        fit_r2:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/FitR2'
            description: Accepted so that a `/derivatives` answer can be sent as it is; not read.
        reduced_velocity:
          type: array
          items:
            type: number
            format: double
          description: v_r = U / (f B), strictly increasing, at least 4 rows.
        warnings:
          type:
          - array
          - 'null'
          items:
            type: string
          description: Accepted so that a `/derivatives` answer can be sent as it is; not read.
      additionalProperties: false
    DerivativeWidths:
      type: object
      description: One number per derivative.
      required:
      - H1
      - H2
      - H3
      - H4
      - A1
      - A2
      - A3
      - A4
      properties:
        A1:
          type: number
          format: double
        A2:
          type: number
          format: double
        A3:
          type: number
          format: double
        A4:
          type: number
          format: double
        H1:
          type: number
          format: double
        H2:
          type: number
          format: double
        H3:
          type: number
          format: double
        H4:
          type: number
          format: double
    DerivativesRequest:
      type: object
      description: '`POST /models/{id}/derivatives`.'
      required:
      - reduced_velocities
      properties:
        amplitudes:
          type:
          - array
          - 'null'
          items:
            $ref: '#/components/schemas/Amplitudes'
          description: |-
            Amplitude-dependent derivatives: a table per pair, in `by_amplitude` (1 to 20;
            not with `heave_amplitude` or `pitch_amplitude`). A non-linear section's
            derivatives change with the amplitude; a linear one's do not.
        heave_amplitude:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Heave amplitude (m), in [1e-6 B, B]; default: the model's reference amplitude (the
            trained one nearest the middle of the range among those recorded at the most
            reduced velocities).
        pitch_amplitude:
          type:
          - number
          - 'null'
          format: double
          description: 'Pitch amplitude (rad), in [1e-6, 0.5]; default: the model''s reference amplitude.'
        reduced_velocities:
          type: array
          items:
            type: number
            description: Reduced velocity v_r = U / (f B)
            maximum: 1000
            minimum: 0.01
          minItems: 1
        reference:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Reference'
            description: A reference to answer beside the model's table (and draw in the SVG plot).
      additionalProperties: false
    DerivativesResponse:
      allOf:
      - $ref: '#/components/schemas/DerivativeTable'
        description: The table, flattened into the response.
      - type: object
        required:
        - warnings
        properties:
          bands:
            oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/DerivativeBands'
              description: |-
                90 % bands (models trained with a selection; absent for fixed hyper-parameters,
                older model files and reference tables).
          by_amplitude:
            type:
            - array
            - 'null'
            items:
              $ref: '#/components/schemas/AmplitudeTable'
            description: |-
              A table per requested amplitude pair (`amplitudes`), in order; the top-level
              table is then the first pair's.
          fit_r2:
            oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/FitR2'
              description: Fit quality (extracted tables only).
          reference:
            oneOf:
            - type: 'null'
            - $ref: '#/components/schemas/DerivativeTable'
              description: |-
                The reference table asked for (`"reference": "flat-plate"`), on the same reduced
                velocities.
          warnings:
            type: array
            items:
              type: string
            description: Warnings.
      description: 'A derivative table with its fit quality and warnings (JSON; CSV on `Accept: text/csv`).'
    Diagram:
      type: object
      description: Every mode's frequency and damping ratio against wind speed, in the request's order.
      required:
      - wind_speeds
      - modes
      properties:
        modes:
          type: array
          items:
            $ref: '#/components/schemas/ModeCurveDto'
          description: Per mode.
        wind_speeds:
          type: array
          items:
            type: number
            format: double
          description: The wind speeds (m/s).
    DiagramRequest:
      type: object
      description: Which V-f / V-g diagram to compute.
      required:
      - wind_speeds
      properties:
        wind_speeds:
          type: array
          items:
            type: number
            format: double
          description: Wind speeds (m/s), strictly increasing, in [0, 1000], at most 2,000.
      additionalProperties: false
    FieldError:
      type: object
      description: One field-level fault.
      required:
      - pointer
      - detail
      properties:
        detail:
          type: string
          description: What is wrong.
        pointer:
          type: string
          description: JSON pointer into the request body (`/records/3/dt`).
    FitR2:
      type: object
      description: R^2 of each least-squares fit, per reduced velocity.
      required:
      - lift_heave
      - moment_heave
      - lift_pitch
      - moment_pitch
      properties:
        lift_heave:
          type: array
          items:
            type: number
            format: double
          description: C_Lh fit (H1, H4).
        lift_pitch:
          type: array
          items:
            type: number
            format: double
          description: C_La fit (H2, H3).
        moment_heave:
          type: array
          items:
            type: number
            format: double
          description: C_Mh fit (A1, A4).
        moment_pitch:
          type: array
          items:
            type: number
            format: double
          description: C_Ma fit (A2, A3).
      additionalProperties: false
    FlatPlateDerivativesRequest:
      type: object
      description: '`POST /reference/flat-plate/derivatives`.'
      required:
      - reduced_velocities
      properties:
        reduced_velocities:
          type: array
          items:
            type: number
            description: Reduced velocity v_r = U / (f B)
            maximum: 1000
            minimum: 0.01
          minItems: 1
      additionalProperties: false
    FlatPlateRecordsRequest:
      type: object
      description: |-
        `POST /reference/flat-plate/records`: every field optional (defaults: the bundled
        model's training set).
      properties:
        air_density:
          type:
          - number
          - 'null'
          format: double
          description: rho (kg/m^3).
        cycles:
          type:
          - integer
          - 'null'
          description: Cycles per record.
          minimum: 0
        heave_amplitudes:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Heave amplitudes (m).
        pitch_amplitudes:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Pitch amplitudes (rad).
        points_per_cycle:
          type:
          - integer
          - 'null'
          description: Samples per cycle.
          minimum: 0
        reduced_velocities:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Reduced velocities v_r = U / (f B).
        width:
          type:
          - number
          - 'null'
          format: double
          description: B (m).
        wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: U (m/s) of every record.
      additionalProperties: false
    FlutterRequest:
      oneOf:
      - $ref: '#/components/schemas/StoredModelFlutterRequest'
        description: On a stored model.
      - $ref: '#/components/schemas/TableFlutterRequest'
        description: On a derivative table.
      description: |-
        `POST /flutter`: a stored model (`model`) or a derivative table (`section` +
        `derivatives`). The form is told by its fields; fields of the other form are refused.
    FlutterResponse:
      type: object
      description: A flutter answer.
      required:
      - iterations
      - warnings
      - method
      - seconds
      properties:
        critical_mode:
          type:
          - integer
          - 'null'
          description: The mode that goes unstable (multimode answers; index in the request's modes).
          minimum: 0
        critical_wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: U_cr (m/s); null when there is no flutter in the range.
        critical_wind_speed_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            `[low, high]` of U_cr (m/s) from the derivatives' 90 % bands (a model's, or a
            table's given `bands`; a section or a bridge: absent when no derivatives have
            bands or an interval would be open: see `warnings`). Each banded derivative moved
            to each limit, the flutter point recomputed, the moves' root sum of squares per
            side; on a bridge a model's (or a table's) derivative moves on every section that
            reads it. A model's offsets are widened 1.5x when the flutter point lies past 0.9
            of its trained reduced velocities (0 the middle, 1 an end), where its bands
            under-cover (see `warnings`); a table's given bands are read as given. A
            time-domain interval also spans the frequency-domain point of the same model's
            derivatives.
        diagram:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Diagram'
            description: The V-f / V-g diagram, when asked for.
        divergence_wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: |-
            U_div (m/s): the static divergence speed, where the wind's stiffness cancels the
            structure's (no oscillation: the flutter search does not see it); null when the
            derivatives make none. From the slopes a static rotation changes (K^2 A3, K^2 H3,
            K^2 P3; a static translation changes no force) read at the table's largest reduced
            velocity as quasi-static: the static limit can lie lower (on Theodorsen's plate a
            reading at v_r 17 is 15 % above it, at v_r 60 5 %), or from the request's
            `static_slopes` where given (the static limit itself). A warning says when it may
            come before flutter.
        divergence_wind_speed_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            U_div's interval `[low, high]` (m/s) from the derivatives' 90 % bands, by
            `critical_wind_speed_interval`'s rule (any answer with bands; read at the top of
            a model's trained range, so a model's is always widened 1.5x). It bounds the
            model's quasi-static reading; the static limit can lie below it (see
            `divergence_wind_speed`).
        flutter_frequency:
          type:
          - number
          - 'null'
          format: double
          description: Flutter frequency (Hz).
        flutter_frequency_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: '`[low, high]` of the flutter frequency (Hz), as `critical_wind_speed_interval`.'
        iterations:
          type: array
          items:
            $ref: '#/components/schemas/Iteration'
          description: The evaluated points.
        method:
          $ref: '#/components/schemas/Method'
          description: Method used.
        reduced_velocity:
          type:
          - number
          - 'null'
          format: double
          description: v_r = U_cr / (f_cr B).
        seconds:
          type: number
          format: double
          description: Wall time (s).
        warnings:
          type: array
          items:
            type: string
          description: Explanations (no flutter in range, extrapolation, ...).
    ForceBands:
      type: object
      description: A prediction's 90 % half-widths.
      required:
      - cl
      - cm
      - lift
      - moment
      properties:
        cl:
          type: number
          format: double
          description: Of C_L.
        cm:
          type: number
          format: double
          description: Of C_M.
        lift:
          type: number
          format: double
          description: Of L (N/m).
        moment:
          type: number
          format: double
          description: Of M (N m/m).
    ForcedMotionDto:
      type: object
      description: A forced harmonic motion x = amplitude sin(2 pi f t).
      required:
      - motion
      - amplitude
      - reduced_velocity
      properties:
        amplitude:
          type: number
          format: double
          description: Amplitude (m for heave, in [1e-6 B, B]; rad for pitch, in [1e-6, 0.5]).
        cycles:
          type:
          - integer
          - 'null'
          description: Cycles, 1 to 100 (default 2).
          minimum: 0
        motion:
          type: string
          description: '`heave` or `pitch`.'
        points_per_cycle:
          type:
          - integer
          - 'null'
          description: Samples per cycle, 8 to 10,000 (default 64).
          minimum: 0
        reduced_velocity:
          type: number
          format: double
          description: v_r = U / (f B).
        wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: U (m/s); default the model's training wind speed.
      additionalProperties: false
    GeneratedRecords:
      type: object
      description: A train body without options, as the record generator answers it.
      required:
      - section
      - records
      properties:
        records:
          type: array
          items:
            $ref: '#/components/schemas/Record'
          description: The records.
        section:
          $ref: '#/components/schemas/Section'
          description: The section.
    HarmonicCandidate:
      type: object
      description: A candidate against the record.
      required:
      - harmonics
      - cl
      - cm
      properties:
        cl:
          type: array
          items:
            type: number
            format: double
          description: Its C_L on the record's samples.
        cm:
          type: array
          items:
            type: number
            format: double
          description: Its C_M.
        harmonics:
          $ref: '#/components/schemas/HarmonicContent'
          description: Its harmonic amplitudes.
        metrics_cl:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Metrics'
            description: The seven metrics of its C_L against the record's (absent for a forced motion).
        metrics_cm:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Metrics'
            description: Of its C_M.
        nrmse_cl:
          type:
          - number
          - 'null'
          format: double
          description: RMS error of C_L over the record's RMS.
        nrmse_cm:
          type:
          - number
          - 'null'
          format: double
          description: Of C_M.
    HarmonicContent:
      type: object
      description: Amplitudes of harmonics 1..n.
      required:
      - cl
      - cm
      properties:
        cl:
          type: array
          items:
            type: number
            format: double
          description: C_L.
        cm:
          type: array
          items:
            type: number
            format: double
          description: C_M.
    HarmonicsRequest:
      type: object
      description: '`POST /models/{id}/harmonics`: a record, or a forced motion (exactly one).'
      properties:
        harmonics:
          type:
          - integer
          - 'null'
          description: Harmonics to report, 1 to 10 (default 5).
          maximum: 10
          minimum: 1
        motion:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ForcedMotionDto'
            description: Or a forced harmonic motion (then there is nothing to score against).
        record:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Record'
            description: A forced heave or pitch record of the model's section, with its forces.
      additionalProperties: false
    HarmonicsResponse:
      type: object
      description: The comparison.
      required:
      - frequency
      - reduced_velocity
      - amplitude
      - model
      - linear
      - dt
      properties:
        amplitude:
          type: number
          format: double
          description: First-harmonic amplitude of the motion (m or rad; pitch's for a coupled record).
        dt:
          type: number
          format: double
          description: Sampling interval (s).
        frequency:
          type: number
          format: double
          description: f (Hz).
        linear:
          $ref: '#/components/schemas/HarmonicCandidate'
          description: Scanlan's linear model with the model's derivatives at this v_r and amplitude.
        model:
          $ref: '#/components/schemas/HarmonicCandidate'
          description: The model.
        record:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/HarmonicContent'
            description: The record's harmonic amplitudes (absent for a forced motion).
        record_cl:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: The record's C_L and C_M (for plots; absent for a forced motion).
        record_cm:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: See `record_cl`.
        reduced_velocity:
          type: number
          format: double
          description: v_r = U / (f B).
    HiddenFeatures:
      type: string
      description: What the hidden neurons compute from the scaled motion inputs z.
      enum:
      - plain
      - homogeneous
    InitialDto:
      type: object
      description: Initial displacements, at rest.
      required:
      - heave
      - pitch
      properties:
        heave:
          type: number
          format: double
          description: h (m).
        pitch:
          type: number
          format: double
          description: a (rad).
      additionalProperties: false
    Iteration:
      type: object
      description: One evaluated wind speed of a flutter search.
      required:
      - wind_speed
      - growth_rate
      - stable
      properties:
        frequency:
          type:
          - number
          - 'null'
          format: double
          description: Its frequency (Hz), when measured.
        growth_rate:
          type: number
          format: double
          description: Growth rate sigma (1/s) of the least stable mode.
        stable:
          type: boolean
          description: sigma < 0.
        wind_speed:
          type: number
          format: double
          description: U (m/s).
    JobList:
      type: object
      description: '`GET /jobs`.'
      required:
      - jobs
      properties:
        jobs:
          type: array
          items:
            $ref: '#/components/schemas/JobView'
          description: Recent jobs, newest first.
    JobView:
      type: object
      description: The job as the API shows it.
      required:
      - id
      - kind
      - status
      - progress
      - created_at
      properties:
        created_at:
          type: string
          format: date-time
          description: RFC 3339.
        error:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Problem'
            description: Why it failed (failed jobs).
        id:
          type: string
          description: Id (`/jobs/{id}`).
        kind:
          $ref: '#/components/schemas/Kind'
        progress:
          type: number
          format: double
          description: Fraction done, in [0, 1].
          maximum: 1
          minimum: 0
        replica:
          type:
          - string
          - 'null'
          description: The replica that runs (or ran) it, with the database store.
        result:
          type:
          - object
          - 'null'
          description: The answer the synchronous request would have given (succeeded jobs).
        status:
          $ref: '#/components/schemas/Status'
    Kind:
      type: string
      description: What a job does.
      enum:
      - train
      - flutter
      - response
      - limit-cycles
    LimitCycle:
      type: object
      description: A limit cycle.
      required:
      - heave_amplitude
      - pitch_amplitude
      properties:
        frequency:
          type:
          - number
          - 'null'
          format: double
          description: Frequency (Hz).
        heave_amplitude:
          type: number
          format: double
          description: Heave amplitude (m).
        heave_amplitude_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            `[low, high]` (m) around `heave_amplitude`, at the pitch interval's ratios. Null
            where that is.
        pitch_amplitude:
          type: number
          format: double
          description: Pitch amplitude (rad).
        pitch_amplitude_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            `[low, high]` (rad) around `pitch_amplitude` from the derivatives' 90 % bands, as
            a bifurcation diagram's rows have it (`pitch_amplitude` times the describing
            function's interval over its estimate at this speed). Null without bands, or
            where the bands allow amplitudes beyond the trained ones.
    LimitCycleRow:
      type: object
      description: One row of the bifurcation diagram.
      required:
      - wind_speed
      - converged
      properties:
        converged:
          type: boolean
          description: Settled (on a limit cycle or at rest).
        describing_function_pitch_amplitude:
          type:
          - number
          - 'null'
          format: double
          description: |-
            The describing-function estimate of the pitch amplitude (rad), a cross-check: 0
            below its onset, null where U_cr(a) does not cross this speed.
        describing_function_pitch_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            The pitch amplitudes `[low, high]` (rad) the derivatives' 90 % bands allow in that
            estimate (each end of the U_cr intervals of `describing_function` inverted; low 0:
            the section may be at rest). Null without bands, or when the bands allow
            amplitudes beyond the trained ones. Near the onset it is wide: the amplitude grows
            as the square root of the distance from it.
        frequency:
          type:
          - number
          - 'null'
          format: double
          description: Frequency (Hz).
        heave_amplitude:
          type:
          - number
          - 'null'
          format: double
          description: Steady heave amplitude (m), as `pitch_amplitude`.
        heave_amplitude_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            `[low, high]` (m) around `heave_amplitude` at the pitch interval's ratios (the
            flutter mode's heave goes with its pitch). Null at rest, and where the pitch
            interval is.
        pitch_amplitude:
          type:
          - number
          - 'null'
          format: double
          description: 'Steady pitch amplitude (rad): 0 below onset, null when it did not settle.'
        pitch_amplitude_interval:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            `[low, high]` (rad) around `pitch_amplitude` from the derivatives' 90 % bands:
            `pitch_amplitude` times the describing function's interval over its estimate
            (the two move alike with the derivatives; the estimate's own bias against the
            time domain cancels in the ratio). Null where either is.
        wind_speed:
          type: number
          format: double
          description: U (m/s).
    LimitCyclesRequest:
      type: object
      description: '`POST /models/{id}/limit-cycles`.'
      required:
      - structure
      - wind_speeds
      properties:
        duration:
          type:
          - number
          - 'null'
          format: double
          description: Simulated time per speed (s); default 2,000.
        initial:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/InitialDto'
            description: Initial displacements; default a quarter of the largest trained pitch amplitude.
        structure:
          $ref: '#/components/schemas/Structure'
          description: The 2-DOF structure.
        wind_speeds:
          type: array
          items:
            type: number
            format: double
          description: Wind speeds (m/s), 1 to 50 (at most 4 million integration steps in all).
          maxItems: 50
          minItems: 1
      additionalProperties: false
    LimitCyclesResponse:
      type: object
      description: The bifurcation diagram.
      required:
      - limit_cycles
      - describing_function
      - warnings
      properties:
        describing_function:
          type: array
          items:
            $ref: '#/components/schemas/AmplitudeFlutter'
          description: |-
            The describing-function estimate: U_cr of the derivatives at pitch amplitudes
            over the trained range (the rows' `describing_function_pitch_amplitude` inverts it).
        limit_cycles:
          type: array
          items:
            $ref: '#/components/schemas/LimitCycleRow'
          description: One row per requested speed, in order.
        warnings:
          type: array
          items:
            type: string
          description: Speeds that did not settle, and why.
    MemberFit:
      type: object
      description: One ensemble member's network of a component.
      required:
      - neurons
      - regularization
      properties:
        neurons:
          type: integer
          description: Hidden neurons.
          minimum: 0
        regularization:
          type: number
          format: double
          description: Tikhonov lambda (as deployed, see [`ComponentSummary::regularization`]).
    Method:
      type: string
      description: Flutter method.
      enum:
      - time-domain
      - frequency-domain
    Metrics:
      type: object
      description: 'Kavrakov-Kareem-Morgenthal comparison metrics, each in [0, 1] (1: identical).'
      required:
      - rms
      - peak
      - phase
      - correlation
      - r2
      - wavelet
      - magnitude
      properties:
        correlation:
          type: number
          format: double
          description: Pearson correlation.
        magnitude:
          type: number
          format: double
          description: Magnitude after DTW alignment.
        peak:
          type: number
          format: double
          description: exp(-|max|x1| - max|x2|| / max|x1|).
        phase:
          type: number
          format: double
          description: exp(-|tau*| / T_phase).
        r2:
          type: number
          format: double
          description: max(1 - SSE / SST, 0).
        rms:
          type: number
          format: double
          description: exp(-|rms1 - rms2| / rms1).
        wavelet:
          type: number
          format: double
          description: Morlet wavelet metric.
    ModalDto:
      type: object
      description: 'The structure in modal space: still-air modes with their shapes at the nodes.'
      required:
      - nodes
      - modes
      properties:
        modes:
          type: array
          items:
            $ref: '#/components/schemas/ModeDto'
          description: The modes (answers keep this order).
        nodes:
          type: array
          items:
            type: number
            format: double
          description: Node positions along the girder axis (m), strictly increasing, at least two.
        sections:
          type:
          - array
          - 'null'
          items:
            $ref: '#/components/schemas/SpanSectionDto'
          description: |-
            Parts of the span with their own aerodynamics; absent: the request's table or
            the path's model acts on the whole girder. Parts not covered carry no wind load.
      additionalProperties: false
    ModeCurveDto:
      type: object
      description: One mode's curves; null where the mode is lost (overdamped, or diverging statically).
      required:
      - frequency
      - damping_ratio
      properties:
        damping_ratio:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: Damping ratio per wind speed.
        damping_ratio_interval:
          type:
          - array
          - 'null'
          items:
            type:
            - array
            - 'null'
            items:
              type: number
              format: double
          description: |-
            `[low, high]` of the damping ratio per wind speed, as `frequency_interval`: where
            it straddles zero the mode may be unstable within the bands.
        frequency:
          type: array
          items:
            type:
            - number
            - 'null'
            format: double
          description: Frequency (Hz) per wind speed.
        frequency_interval:
          type:
          - array
          - 'null'
          items:
            type:
            - array
            - 'null'
            items:
              type: number
              format: double
          description: |-
            `[low, high]` of the frequency per wind speed from the derivatives' 90 % bands,
            by `critical_wind_speed_interval`'s rule (each banded derivative moved to each
            limit, the diagram drawn again, the moves' root sum of squares per side); null
            where the mode is lost in the answer or in a move. Absent without bands.
    ModeDto:
      type: object
      description: One still-air mode.
      required:
      - frequency
      - damping_ratio
      - generalized_mass
      properties:
        damping_ratio:
          type: number
          format: double
          description: Viscous damping ratio, in [0, 1).
          minimum: 0
          exclusiveMaximum: 1
        frequency:
          type: number
          format: double
          description: Natural frequency (Hz).
          exclusiveMinimum: 0
        generalized_mass:
          type: number
          format: double
          description: phi^T M phi of the shape as given (1 for mass-normalised shapes).
          exclusiveMinimum: 0
        lateral:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: 'Lateral shape p (m) at the nodes, positive downwind; absent: zero.'
        torsion:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: 'Torsional shape a (rad) at the nodes, nose-up; absent: zero.'
        vertical:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: 'Vertical shape h (m) at the nodes, positive downward; absent: zero.'
      additionalProperties: false
    ModelFlutterRequest:
      type: object
      description: '`POST /models/{id}/flutter`: the model is the one in the path.'
      properties:
        diagram:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DiagramRequest'
            description: A V-f / V-g diagram at these wind speeds (frequency domain).
        initial_pitch:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Time domain: the initial pitch displacement (rad) of every run, at most the largest
            trained pitch amplitude; default the reference pitch amplitude (listed in the
            model's `domain`). Each run starts in the shape of the frequency-domain flutter mode
            of the model's derivatives (heave in its ratio and phase to the pitch), or from
            pitch alone when the frequency domain finds no flutter. By default a superposed
            model's runs read each motion where the frequency domain reads its derivatives, its
            reference amplitude, their forces scaled linearly, so both methods answer at the
            same amplitudes; given, each motion is read at its own amplitude (the pitch lowered
            if the mode's heave would exceed 90 % of the largest trained heave; a motion outside
            its trained amplitudes at the nearest). For an amplitude-dependent (non-linear)
            section the onset found depends on it: a small one gives the linear onset (see also
            `/models/{id}/limit-cycles`).
        method:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Method'
            description: |-
              Method: for `structure`, default time-domain, or frequency-domain when a motion's
              records have one amplitude and no `initial_pitch` is given (the method to trust
              there; a warning says so); frequency-domain for `modal` (the only one there).
        modal:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ModalDto'
            description: 'The bridge in modal space (or give `structure`): frequency domain only.'
        static_slopes:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/StaticSlopes'
            description: |-
              The section's static coefficients' slopes from a static test: static divergence
              is read from them instead of the stiffness derivatives at the largest reduced
              velocity (see StaticSlopes). With `modal.sections`, give each section's own.
        structure:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Structure'
            description: The 2-DOF section structure (or give `modal`).
        tolerance:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Tolerance on U_cr (m/s): of the time-domain search, or of the multimode
            refinement (default 0.005).
        wind_speed_range:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Wind-speed bracket [lo, hi] (m/s); default from the structure and the model.
      additionalProperties: false
    ModelForm:
      type: string
      description: How the networks make the forces.
      enum:
      - superposed
      - coupled
    ModelList:
      type: object
      description: '`GET /models`.'
      required:
      - models
      properties:
        models:
          type: array
          items:
            $ref: '#/components/schemas/ModelSummary'
          description: Summaries, by id.
    ModelSummary:
      type: object
      description: The model summary of the API.
      required:
      - id
      - version
      - created_at
      - section
      - form
      - features
      - lag_poles
      - components
      - rows
      - domain
      - training_seconds
      - seed
      - ensemble
      properties:
        bands:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/BandSummary'
            description: |-
              The derivative bands' calibration (absent for fixed hyper-parameters and older
              model files).
        components:
          $ref: '#/components/schemas/ComponentSummaries'
          description: |-
            The four components' networks (in the coupled form one network gives C_L and C_M
            of both motions: `cl_h` equals `cl_a`, `cm_h` equals `cm_a`).
        created_at:
          type: string
          format: date-time
          description: RFC 3339 time of training.
        domain:
          $ref: '#/components/schemas/TrainingDomain'
          description: Training domain.
        ensemble:
          type: integer
          description: Networks per motion (their mean is the prediction).
          minimum: 0
        features:
          $ref: '#/components/schemas/HiddenFeatures'
          description: What the networks' hidden neurons compute (all networks of a model share it).
        form:
          $ref: '#/components/schemas/ModelForm'
          description: The model form.
        id:
          type: string
          description: Id.
        lag_poles:
          type: array
          items:
            type: number
            format: double
          description: |-
            Poles (on K) of the lag states the networks read beside each motion's state;
            empty: a memoryless model.
        rows:
          $ref: '#/components/schemas/Rows'
          description: |-
            Training rows of each motion's network (in the coupled form both count the one
            network's rows).
        section:
          $ref: '#/components/schemas/Section'
          description: Section.
        seed:
          type: integer
          format: int64
          description: Seed.
          minimum: 0
        selection:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Selections'
            description: Selection grids and choices per motion (absent when nothing was cross-validated).
        training_seconds:
          type: number
          format: double
          description: Training wall time (s).
        version:
          type: integer
          format: int64
          description: 'Version: 1 for a new id, +1 on every retraining.'
          minimum: 0
    ModelVersions:
      type: object
      description: '`GET /models/{id}/versions`.'
      required:
      - versions
      properties:
        versions:
          type: array
          items:
            $ref: '#/components/schemas/VersionDto'
          description: |-
            Every committed version the store keeps, oldest first (the file store keeps
            only the latest).
    NonlinearPlateRecordsRequest:
      type: object
      description: |-
        `POST /reference/nonlinear-plate/records`: the flat plate's options (every field
        optional) and the saturation. Defaults: ten reduced velocities 2..15.5, pitch
        amplitudes 0.5-12 degrees, heave amplitudes by the paper's rule
        h = tan(a) U / (2 pi f), 40 points per cycle, 2 cycles, a_s = 6 degrees.
      properties:
        air_density:
          type:
          - number
          - 'null'
          format: double
          description: rho (kg/m^3).
        coupled_heave_ratios:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Heave amplitudes of the coupled records as fractions of the paper's rule for their
            pitch amplitude (default 0.5).
        coupled_phases:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Phases (rad) by which heave leads pitch in the coupled records (default 0, pi/2,
            pi, 3 pi/2; empty: no coupled records).
        cycles:
          type:
          - integer
          - 'null'
          description: Cycles per record.
          minimum: 0
        heave_amplitudes:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Heave amplitudes (m); default by the paper's rule from the pitch amplitudes.
        linear:
          type:
          - boolean
          - 'null'
          description: '`true`: no saturation (the linear Jones-Wagner plate); not with `saturation_angle`.'
        pitch_amplitudes:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Pitch amplitudes (rad).
        points_per_cycle:
          type:
          - integer
          - 'null'
          description: Samples per cycle.
          minimum: 0
        reduced_velocities:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Reduced velocities v_r = U / (f B).
        saturation_angle:
          type:
          - number
          - 'null'
          format: double
          description: Saturation angle a_s (rad) of the circulatory input, in (0, pi/2].
        width:
          type:
          - number
          - 'null'
          format: double
          description: B (m).
        wind_speed:
          type:
          - number
          - 'null'
          format: double
          description: U (m/s) of every record.
      additionalProperties: false
    Prediction:
      type: object
      description: Forces predicted for a motion history.
      required:
      - cl
      - cm
      - lift
      - moment
      - components
      - warnings
      properties:
        band_half_widths:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ForceBands'
            description: |-
              The forces' 90 % half-widths, the same at every sample: `cl` +- `band_half_widths.cl`
              holds the section's C_L at 90 % of the samples of a history like the records. From
              the errors of networks trained without a record group on that group's records
              (their noise included), per moving motion, widened towards the ends of its trained
              reduced velocities at the history's dominant one, the two motions combined
              root-sum-square. They say nothing beyond the trained motion states (the warnings
              say when a history leaves them). Null for a model without force bands (trained
              with fixed `neurons` and `regularization`, or stored before 2026-12-25).
        cl:
          type: array
          items:
            type: number
            format: double
          description: C_L = C_Lh + C_La.
        cm:
          type: array
          items:
            type: number
            format: double
          description: C_M = C_Mh + C_Ma.
        components:
          $ref: '#/components/schemas/ComponentHistories'
          description: The components.
        lift:
          type: array
          items:
            type: number
            format: double
          description: L (N/m), positive downward.
        moment:
          type: array
          items:
            type: number
            format: double
          description: M (N m/m), nose-up.
        warnings:
          type: array
          items:
            type: string
          description: Where the motion leaves the training domain.
    PredictionRequest:
      type: object
      description: '`POST /models/{id}/predict`: motion histories (absent = zero).'
      required:
      - wind_speed
      - dt
      properties:
        dt:
          type: number
          description: Sampling interval dt (s)
          maximum: 1000
          minimum: 1e-9
        heave:
          type:
          - array
          - 'null'
          items:
            type: number
          minItems: 16
        pitch:
          type:
          - array
          - 'null'
          items:
            type: number
          minItems: 16
        wind_speed:
          type: number
          description: Wind speed U (m/s)
          maximum: 1000
          exclusiveMinimum: 0
      additionalProperties: false
    Problem:
      type: object
      description: |-
        A problem response (RFC 9457 problem details, `application/problem+json`). It is
        also read back: a shared job's problem is stored as JSON.
      required:
      - type
      - title
      - status
      - detail
      properties:
        detail:
          type: string
          description: Human-readable detail naming the field.
        errors:
          type: array
          items:
            $ref: '#/components/schemas/FieldError'
          description: Field errors.
        status:
          type: integer
          format: int32
          description: HTTP status.
          minimum: 0
        title:
          type: string
          description: Short title.
        type:
          type: string
          description: Problem type URI (a stable tag).
    Readiness:
      type: object
      description: '`GET /health/ready`.'
      required:
      - ready
      - models
      - skipped
      properties:
        models:
          type: integer
          description: Models in memory.
          minimum: 0
        ready:
          type: boolean
          description: Loaded and not draining.
        reason:
          type:
          - string
          - 'null'
          description: Why the replica is not ready although loaded (the database store unreachable).
        skipped:
          type: array
          items:
            $ref: '#/components/schemas/SkippedFile'
          description: Files skipped at load, with reasons.
    Record:
      type: object
      description: |-
        One forced-oscillation record. A single-motion record (`heave` or `pitch`) gives
        `displacement`; a `coupled` record gives both motions at once, `heave` and `pitch`.
        Exactly one force pair: `lift` + `moment` (N/m, N m/m) or `cl` + `cm`; velocities,
        accelerations and frequency are estimated when absent.
      required:
      - motion
      - wind_speed
      - dt
      properties:
        acceleration:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Acceleration of a single-motion record; estimated when absent.
        cl:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Lift coefficient L / (0.5 rho U^2 B), with `cm`.
        cm:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Moment coefficient M / (0.5 rho U^2 B^2), with `cl`.
        displacement:
          type:
          - array
          - 'null'
          items:
            type: number
          minItems: 16
        dt:
          type: number
          description: Sampling interval dt (s)
          maximum: 1000
          minimum: 1e-9
        frequency:
          type:
          - number
          - 'null'
          format: double
          description: Oscillation frequency (Hz); estimated from the displacement spectrum when absent.
        heave:
          type:
          - array
          - 'null'
          items:
            type: number
          minItems: 16
        heave_acceleration:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: h''(t) of a coupled record; estimated when absent.
        heave_velocity:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: h'(t) of a coupled record; estimated when absent.
        lift:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Lift (N/m), with `moment`.
        moment:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Moment (N m/m), with `lift`.
        motion:
          type: string
          description: '`heave`, `pitch` or `coupled`.'
          pattern: ^(heave|pitch|coupled)$
        pitch:
          type:
          - array
          - 'null'
          items:
            type: number
          minItems: 16
        pitch_acceleration:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: a''(t) of a coupled record; estimated when absent.
        pitch_velocity:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: a'(t) of a coupled record; estimated when absent.
        velocity:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Velocity of a single-motion record; estimated when absent.
        wind_speed:
          type: number
          description: Wind speed U (m/s)
          maximum: 1000
          exclusiveMinimum: 0
      additionalProperties: false
    Reference:
      type: string
      description: Reference derivatives.
      enum:
      - flat-plate
    ResponseDto:
      type: object
      description: A response history.
      required:
      - time
      - heave
      - pitch
      - lift
      - moment
      - growth_rate
      - warnings
      properties:
        frequency:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Frequency (Hz) of the mode that dominates the end of the run (a matrix-pencil fit
            of both motions over the second half), as the flutter search's simulations report.
        growth_rate:
          type: number
          format: double
          description: Growth rate (1/s) of the energy envelope over the run's second half.
        heave:
          type: array
          items:
            type: number
            format: double
          description: h (m).
        lift:
          type: array
          items:
            type: number
            format: double
          description: Lift (N/m, down).
        limit_cycle:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/LimitCycle'
            description: |-
              The limit cycle the run settled on (the last two fifths' pitch peaks within 1 %),
              or null.
        moment:
          type: array
          items:
            type: number
            format: double
          description: Moment (N m/m, nose-up).
        pitch:
          type: array
          items:
            type: number
            format: double
          description: a (rad).
        static_deflection:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/StaticDeflection'
            description: |-
              The mean displacements the run settled on without oscillating (a static
              divergence, or a mean force): then there is no limit cycle. Absent otherwise.
        time:
          type: array
          items:
            type: number
            format: double
          description: Time (s).
        warnings:
          type: array
          items:
            type: string
          description: Explanations (left the trained amplitudes, still growing, ...).
    ResponseRequest:
      type: object
      description: '`POST /models/{id}/response`.'
      required:
      - structure
      - wind_speed
      - duration
      - initial
      properties:
        dt:
          type:
          - number
          - 'null'
          format: double
          description: Time step (s); default T_a / 100.
        duration:
          type: number
          format: double
          description: Simulated time (s).
          exclusiveMinimum: 0
        every:
          type:
          - integer
          - 'null'
          description: Keep every n-th step (default 1).
          minimum: 1
        initial:
          $ref: '#/components/schemas/InitialDto'
          description: Initial displacements (inside the trained amplitudes).
        structure:
          $ref: '#/components/schemas/Structure'
          description: The 2-DOF structure.
        wind_speed:
          type: number
          format: double
          description: U (m/s).
          exclusiveMinimum: 0
      additionalProperties: false
    Rows:
      type: object
      description: A count per motion (training rows, held-out groups).
      required:
      - heave
      - pitch
      properties:
        heave:
          type: integer
          description: Heave rows.
          minimum: 0
        pitch:
          type: integer
          description: Pitch rows.
          minimum: 0
    Section:
      type: object
      description: A deck cross-section.
      required:
      - width
      - air_density
      properties:
        air_density:
          type: number
          description: Air density rho (kg/m^3)
          maximum: 100
          exclusiveMinimum: 0
        description:
          type:
          - string
          - 'null'
          description: Free text.
        width:
          type: number
          description: Chord width B (m)
          maximum: 1000
          exclusiveMinimum: 0
      additionalProperties: false
    Selection:
      type: object
      description: What a motion model's selection measured.
      required:
      - neuron_grid
      - regularization_grid
      - folds
      - tolerance
      - criterion
      - targets
      properties:
        criterion:
          $ref: '#/components/schemas/SelectionCriterion'
          description: What the rule minimised.
        folds:
          type: integer
          description: Folds (whole reduced velocities held out).
          minimum: 0
        neuron_grid:
          type: array
          items:
            type: integer
            minimum: 0
          description: Neuron counts tried.
        regularization_grid:
          type: array
          items:
            type: number
            format: double
          description: Lambdas tried.
        targets:
          type: array
          items:
            $ref: '#/components/schemas/TargetGrid'
          description: 'Per target: C_L, C_M.'
        tolerance:
          type: number
          format: double
          description: Equivalence tolerance of the selection rule.
    SelectionCriterion:
      type: string
      description: What the selection of neurons and lambda minimises over the held-out record groups.
      enum:
      - forces
      - derivatives
      - both
    Selections:
      type: object
      description: |-
        Selections per network: each motion's in the superposed form, the one network's in
        the coupled form (a network whose hyper-parameters were fixed has none).
      properties:
        coupled:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Selection'
            description: The network on both motions (coupled).
        heave:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Selection'
            description: Heave network (superposed).
        pitch:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Selection'
            description: Pitch network (superposed).
    SkippedFile:
      type: object
      description: A model file the store could not load.
      required:
      - file
      - reason
      properties:
        file:
          type: string
          description: File (or location) name.
        reason:
          type: string
          description: Why.
    SpanSectionDto:
      type: object
      description: |-
        A part of the girder with its own aerodynamics: a derivative table (with its section,
        default the request's) or a stored model.
      required:
      - from
      - to
      properties:
        derivatives:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DerivativeTableInput'
            description: A derivative table acting here.
        from:
          type: number
          format: double
          description: Start (m along the girder axis).
        model:
          type:
          - string
          - 'null'
          description: A stored model whose extracted derivatives act here.
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
        section:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Section'
            description: |-
              The cross-section of `derivatives` (default: the request's `section`, or the
              path's model's).
        static_slopes:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/StaticSlopes'
            description: |-
              This part's static coefficients' slopes, when measured (see the request's
              `static_slopes`).
        to:
          type: number
          format: double
          description: End (m), > from.
      additionalProperties: false
    StaticDeflection:
      type: object
      description: Displacements of a static equilibrium.
      required:
      - heave
      - pitch
      properties:
        heave:
          type: number
          format: double
          description: h (m).
        pitch:
          type: number
          format: double
          description: a (rad).
    StaticSlopes:
      type: object
      description: |-
        The slopes (per rad, at the deck's mean angle) of a section's static coefficients from
        a static test, in the API's conventions: C_D = D / (0.5 rho U^2 B), C_L = L / (0.5 rho
        U^2 B) with lift positive downward, C_M = M / (0.5 rho U^2 B^2) nose-up (Theodorsen's
        plate about mid-chord: lift -6.283, moment 1.571). Static divergence is then read at
        the static limit itself, not from the stiffness derivatives at the table's (or
        model's) largest reduced velocity, which on the plate find it 15 % late at v_r 17. A
        given moment slope's U_div has no interval (the derivatives' bands say nothing of it:
        ask again with the slope's own limits).
      required:
      - moment
      properties:
        drag:
          type:
          - number
          - 'null'
          format: double
          description: 'dC_D/da (per rad); absent: read from the table''s P3 at its largest v_r.'
          maximum: 1000
          minimum: -1000
        lift:
          type:
          - number
          - 'null'
          format: double
          description: |-
            dC_L/da (per rad); absent: read from the table's H3 at its largest v_r (it acts
            only on bridge modes that move vertically where they twist).
          maximum: 1000
          minimum: -1000
        moment:
          type: number
          format: double
          description: dC_M/da (per rad).
          maximum: 1000
          minimum: -1000
      additionalProperties: false
    Status:
      type: string
      description: A job's status as the API shows it.
      enum:
      - queued
      - running
      - succeeded
      - failed
      - cancelled
    StoredModelFlutterRequest:
      type: object
      description: '`POST /flutter` on a stored model.'
      required:
      - model
      properties:
        diagram:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DiagramRequest'
            description: A V-f / V-g diagram at these wind speeds.
        initial_pitch:
          type:
          - number
          - 'null'
          format: double
          description: 'Time domain: the initial pitch displacement (rad); see the model route.'
        method:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Method'
            description: 'Method: default as on the model route.'
        modal:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ModalDto'
            description: The bridge in modal space (or give `structure`).
        model:
          type: string
          description: The stored model's id.
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
        static_slopes:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/StaticSlopes'
            description: |-
              The section's static coefficients' slopes from a static test: static divergence
              is read from them instead of the stiffness derivatives at the largest reduced
              velocity (see StaticSlopes). With `modal.sections`, give each section's own.
        structure:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Structure'
            description: The 2-DOF section structure (or give `modal`).
        tolerance:
          type:
          - number
          - 'null'
          format: double
          description: Tolerance on U_cr (m/s).
        wind_speed_range:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Wind-speed bracket [lo, hi] (m/s).
      additionalProperties: false
    Structure:
      type: object
      description: Sectional properties of the 2-DOF structure, per unit span.
      required:
      - mass
      - inertia
      - heave_frequency
      - pitch_frequency
      - damping_ratio
      properties:
        damping_ratio:
          type: number
          format: double
          description: Damping ratio of both modes (viscous), in [0, 1).
          minimum: 0
          exclusiveMaximum: 1
        heave_damping_ratio:
          type:
          - number
          - 'null'
          format: double
          description: Heave damping ratio, overriding `damping_ratio`.
          minimum: 0
          exclusiveMaximum: 1
        heave_frequency:
          type: number
          format: double
          description: Heave natural frequency f_h (Hz).
          exclusiveMinimum: 0
        inertia:
          type: number
          format: double
          description: Mass moment of inertia I (kg m^2/m).
          exclusiveMinimum: 0
        mass:
          type: number
          format: double
          description: Mass m (kg/m).
          exclusiveMinimum: 0
        pitch_damping_ratio:
          type:
          - number
          - 'null'
          format: double
          description: Pitch damping ratio, overriding `damping_ratio`.
          minimum: 0
          exclusiveMaximum: 1
        pitch_frequency:
          type: number
          format: double
          description: Pitch natural frequency f_a (Hz).
          exclusiveMinimum: 0
      additionalProperties: false
    TableBands:
      type: object
      description: |-
        Given bands of a table's derivatives; a missing one has no width. H1..A4 act on
        every answer with bands; the lateral ones (H5, H6, A5, A6, P1..P6) on a bridge's
        (a 2-DOF section has no lateral motion: checked, not read), each only where the
        table has that derivative.
      properties:
        A1:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        A2:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        A3:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        A4:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        A5:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        A6:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H1:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H2:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H3:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H4:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H5:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        H6:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P1:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P2:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P3:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P4:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P5:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
        P6:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Band'
      additionalProperties: false
    TableFlutterRequest:
      type: object
      description: '`POST /flutter` on a derivative table (always frequency domain).'
      required:
      - section
      - derivatives
      properties:
        derivatives:
          $ref: '#/components/schemas/DerivativeTableInput'
          description: The derivative table (at least 4 rows, increasing v_r; any of the 18).
        diagram:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/DiagramRequest'
            description: A V-f / V-g diagram at these wind speeds.
        modal:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ModalDto'
            description: The bridge in modal space (or give `structure`).
        section:
          $ref: '#/components/schemas/Section'
          description: The section the table belongs to.
        static_slopes:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/StaticSlopes'
            description: |-
              The section's static coefficients' slopes from a static test: static divergence
              is read from them instead of the stiffness derivatives at the largest reduced
              velocity (see StaticSlopes). With `modal.sections`, give each section's own.
        structure:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/Structure'
            description: The 2-DOF section structure (or give `modal`).
        wind_speed_range:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Wind-speed bracket [lo, hi] (m/s).
      additionalProperties: false
    TargetGrid:
      type: object
      description: |-
        One target's selection grid: validation MSE of the standardised target, mean and
        standard deviation over folds, `[neuron][lambda]`.
      required:
      - mean_mse
      - std_mse
      - neurons
      - regularization
      - validation_mse
      properties:
        derivative_error:
          type:
          - array
          - 'null'
          items:
            type: array
            items:
              type: number
              format: double
          description: |-
            The held-out groups' derivative error, mean over folds, `[neuron][lambda]`: the
            squared error of the component's two derivatives at the reference amplitude
            (listed in the model's `domain`), relative to its magnitude, averaged over the
            fold's groups (the `derivatives` criterion). Absent when no group could be scored,
            and for models trained before it was measured.
        mean_mse:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: Mean over folds.
        neurons:
          type: integer
          description: Chosen neuron count.
          minimum: 0
        regularization:
          type: number
          format: double
          description: Chosen lambda.
        std_mse:
          type: array
          items:
            type: array
            items:
              type: number
              format: double
          description: Standard deviation over folds (population).
        validation_mse:
          type: number
          format: double
          description: Mean validation MSE of the chosen cell.
    TrainRequest:
      type: object
      description: '`POST /models/{id}/train` (JSON).'
      required:
      - section
      - records
      properties:
        records:
          type: array
          items:
            $ref: '#/components/schemas/Record'
          description: The records.
        section:
          $ref: '#/components/schemas/Section'
          description: The section.
        training:
          $ref: '#/components/schemas/Training'
          description: Options.
      additionalProperties: false
    Training:
      type: object
      description: '`training` of a train request; every field optional.'
      properties:
        cycles:
          type:
          - integer
          - 'null'
          description: Cycles N_c to keep.
          minimum: 0
        ensemble:
          type:
          - integer
          - 'null'
          description: |-
            Networks per motion, 1..=32 (default 2); the model predicts their mean. After a
            selection, member k takes each component's k-th (neurons, lambda) cell by the
            selection's rule (member 0 the chosen one) on its own seed, and the bands are
            calibrated on the ensemble; with fixed neurons and lambda, the members differ by
            seed alone.
          minimum: 0
        features:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/HiddenFeatures'
            description: |-
              What the hidden neurons compute: `plain` (default, the classic ELM) or
              `homogeneous` (derivatives and flutter from harmonic records more accurate,
              especially at small amplitudes; forces under arbitrary, non-harmonic motion much
              worse: see BENCHMARKS.md, "Homogeneous features").
        folds:
          type:
          - integer
          - 'null'
          description: Cross-validation folds (default 5).
          minimum: 0
        form:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/ModelForm'
            description: |-
              `superposed` (a network per motion, forces added) or `coupled` (one network on
              both motions); default coupled when any record is coupled, else superposed.
        lag_poles:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: |-
            Poles (on K = B omega / U, at most 4, each in [0.01, 100]) of lag states of each
            motion's displacement and velocity, z' = beta (x - z) in reduced time U t / B, given
            to the networks beside the instantaneous motion: a memory, for frequency-dependent
            aerodynamics. `[]` for none (a network of the instantaneous motion alone); default
            `[0.45]` for both forms (BENCHMARKS.md, "Lag-state inputs in the service").
        neuron_grid:
          type:
          - array
          - 'null'
          items:
            type: integer
            minimum: 0
          description: Neuron counts to try.
        neurons:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/AutoOr_u64'
            description: Hidden neurons (1..=5000) or "auto".
        points_per_cycle:
          type:
          - integer
          - 'null'
          description: Points per cycle N_tp to keep.
          minimum: 0
        regularization:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/AutoOr_f64'
            description: Tikhonov lambda (>= 0) or "auto".
        regularization_grid:
          type:
          - array
          - 'null'
          items:
            type: number
            format: double
          description: Lambdas to try.
        seed:
          type:
          - integer
          - 'null'
          format: int64
          description: Seed of the hidden layer (default 0).
          minimum: 0
        selection_criterion:
          oneOf:
          - type: 'null'
          - $ref: '#/components/schemas/SelectionCriterion'
            description: |-
              What the selection of neurons and lambda minimises: `both` (default), `forces`
              or `derivatives`.
        skip_cycles:
          type:
          - integer
          - 'null'
          description: Cycles to skip at the start.
          minimum: 0
      additionalProperties: false
    TrainingDomain:
      type: object
      description: What the model may be asked without extrapolating.
      required:
      - reduced_velocity
      - heave_amplitude
      - pitch_amplitude
      - heave_reference_amplitude
      - pitch_reference_amplitude
      properties:
        heave_amplitude:
          type: array
          items:
            type: number
            format: double
          description: |-
            Heave amplitudes (m), [lo, hi]: each record's largest sqrt(h^2 + (h' / omega)^2)
            at its frequency, which is a harmonic record's amplitude however it is sampled.
        heave_reference_amplitude:
          type: number
          format: double
          description: |-
            The heave amplitude (m) derivatives and flutter answers are read at by default,
            and the bands calibrated at: the record amplitude nearest the middle of
            `heave_amplitude` (the larger of two as near) among those recorded at the most
            reduced velocities (at least half as many as the best-covered amplitude).
        pitch_amplitude:
          type: array
          items:
            type: number
            format: double
          description: Pitch amplitudes (rad), [lo, hi], read like the heave's.
        pitch_reference_amplitude:
          type: number
          format: double
          description: The same of pitch (rad).
        reduced_velocity:
          type: array
          items:
            type: number
            format: double
          description: Reduced velocities both motions were trained on, [lo, hi].
    VersionDto:
      type: object
      description: One committed version of a model.
      required:
      - version
      - created_at
      - checksum
      properties:
        checksum:
          type: string
          description: '`sha256:<hex>` of the stored model bytes.'
        created_at:
          type: string
          format: date-time
          description: RFC 3339 time of training.
        version:
          type: integer
          format: int64
          description: The version (`?version=N` on the analysis routes).
          minimum: 1
  responses:
    Problem:
      description: Problem details (RFC 9457)
      content:
        application/problem+json:
          schema:
            $ref: '#/components/schemas/Problem'
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
tags:
- name: health
  description: Liveness, readiness, metrics, this contract
- name: models
  description: Stored section models
- name: analysis
  description: Forces, derivatives, comparison metrics
- name: flutter
  description: Critical flutter wind speed
- name: jobs
  description: Background jobs
- name: reference
  description: The flat plate (Theodorsen)
