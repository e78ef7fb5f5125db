openapi: 3.0.3
info:
  title: aeroelm
  version: 0.1.0
  description: >
    Extreme-learning-machine models of the self-excited aerodynamic loads of bridge decks:
    training from forced-oscillation records, forces under arbitrary motion, Scanlan
    flutter derivatives and flutter. SI units, radians, Scanlan signs (h and lift positive
    downward, pitch and moment positive nose-up). Errors are RFC 9457 problem details.
    Train, model deletion and job cancellation need `Authorization: Bearer <token>` when
    the server has a token. Synchronous analyses are bounded by the server's analysis
    timeout (504 past it, the work is cancelled); `Prefer: respond-async` runs
    trainings and flutter searches as jobs, which are not bounded. A wrong method on a route is 405 with Allow;
    a request body that stalls longer than the server's client timeout is 408.
paths:
  /health/live:
    get:
      summary: Liveness
      responses:
        "200": { description: The process is alive. }
  /health/ready:
    get:
      summary: Readiness (503 before the store is loaded and while draining)
      responses:
        "200": { description: Ready, content: { application/json: { schema: { $ref: "#/components/schemas/Readiness" } } } }
        "503": { description: Not ready, content: { application/json: { schema: { $ref: "#/components/schemas/Readiness" } } } }
  /metrics:
    get:
      summary: Prometheus metrics
      responses:
        "200": { description: Exposition text, content: { text/plain: { schema: { type: string } } } }
  /openapi.yaml:
    get:
      summary: This description
      responses:
        "200": { description: OpenAPI YAML, content: { application/yaml: { schema: {} } } }
  /models:
    get:
      summary: All models
      responses:
        "200":
          description: Model summaries
          content:
            application/json:
              schema:
                type: object
                required: [models]
                properties:
                  models: { type: array, items: { $ref: "#/components/schemas/ModelSummary" } }
  /models/{id}:
    parameters: [{ $ref: "#/components/parameters/ModelId" }]
    get:
      summary: One model
      responses:
        "200": { description: Summary, content: { application/json: { schema: { $ref: "#/components/schemas/ModelSummary" } } } }
        "404": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
    delete:
      summary: Delete a model
      security: [{ bearer: [] }, {}]
      responses:
        "204": { description: Deleted }
        "401": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
  /models/{id}/train:
    parameters:
      - { $ref: "#/components/parameters/ModelId" }
      - { $ref: "#/components/parameters/Prefer" }
    post:
      summary: Train (or retrain, as version + 1) a section model
      security: [{ bearer: [] }, {}]
      requestBody:
        required: true
        content:
          application/json: { schema: { $ref: "#/components/schemas/TrainRequest" } }
      responses:
        "201": { description: Trained, content: { application/json: { schema: { $ref: "#/components/schemas/ModelSummary" } } } }
        "202": { $ref: "#/components/responses/Accepted" }
        "400": { $ref: "#/components/responses/Problem" }
        "401": { $ref: "#/components/responses/Problem" }
        "413": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "503": { $ref: "#/components/responses/Problem" }
  /models/{id}/predict:
    parameters: [{ $ref: "#/components/parameters/ModelId" }]
    post:
      summary: Forces for motion histories
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [wind_speed, dt]
              properties:
                wind_speed: { type: number, minimum: 0, exclusiveMinimum: true, maximum: 1000, description: "U (m/s)" }
                dt: { type: number, minimum: 1.0e-9, maximum: 1000, description: "Sampling interval (s)" }
                heave: { type: array, items: { type: number }, minItems: 16, description: "h(t) (m)" }
                pitch: { type: array, items: { type: number }, minItems: 16, description: "a(t) (rad); same length as heave" }
      responses:
        "200": { description: Forces, content: { application/json: { schema: { $ref: "#/components/schemas/Prediction" } } } }
        "400": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
        "413": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "504": { $ref: "#/components/responses/Problem" }
  /models/{id}/derivatives:
    parameters: [{ $ref: "#/components/parameters/ModelId" }]
    post:
      summary: Scanlan flutter derivatives extracted from the model
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [reduced_velocities]
              properties:
                reduced_velocities: { type: array, items: { type: number, minimum: 0.01, maximum: 1000 }, minItems: 1 }
                heave_amplitude: { type: number, description: "m, in [1e-6 B, B]; default: middle of the trained range" }
                pitch_amplitude: { type: number, minimum: 1.0e-6, maximum: 0.5, description: "rad; default: middle of the trained range" }
      responses:
        "200":
          description: "Derivative table (JSON, or CSV with Accept: text/csv)"
          content:
            application/json: { schema: { $ref: "#/components/schemas/DerivativesResponse" } }
            text/csv: { schema: { type: string } }
        "400": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
        "413": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "504": { $ref: "#/components/responses/Problem" }
  /models/{id}/flutter:
    parameters:
      - { $ref: "#/components/parameters/ModelId" }
      - { $ref: "#/components/parameters/Prefer" }
    post:
      summary: Critical flutter wind speed of the model on a structure
      requestBody:
        required: true
        content:
          application/json: { schema: { $ref: "#/components/schemas/FlutterRequest" } }
      responses:
        "200": { description: Result, content: { application/json: { schema: { $ref: "#/components/schemas/FlutterResponse" } } } }
        "202": { $ref: "#/components/responses/Accepted" }
        "400": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "503": { $ref: "#/components/responses/Problem" }
        "504": { $ref: "#/components/responses/Problem" }
  /flutter:
    parameters: [{ $ref: "#/components/parameters/Prefer" }]
    post:
      summary: Flutter on a stored model (`model`) or on a user's derivative table (`section` + `derivatives`)
      requestBody:
        required: true
        content:
          application/json: { schema: { $ref: "#/components/schemas/FlutterRequest" } }
      responses:
        "200": { description: Result, content: { application/json: { schema: { $ref: "#/components/schemas/FlutterResponse" } } } }
        "202": { $ref: "#/components/responses/Accepted" }
        "400": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "503": { $ref: "#/components/responses/Problem" }
        "504": { $ref: "#/components/responses/Problem" }
  /compare:
    post:
      summary: Kavrakov-Kareem-Morgenthal comparison metrics of two time histories
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [reference, candidate, dt]
              properties:
                reference: { type: array, items: { type: number } }
                candidate: { type: array, items: { type: number } }
                dt: { type: number }
                phase_time_scale: { type: number }
      responses:
        "200": { description: Metrics, content: { application/json: { schema: { $ref: "#/components/schemas/Metrics" } } } }
        "400": { $ref: "#/components/responses/Problem" }
        "413": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
        "504": { $ref: "#/components/responses/Problem" }
  /reference/flat-plate/records:
    post:
      summary: Generated flat-plate (Theodorsen) records, a train body ready to POST
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              properties:
                width: { type: number }
                air_density: { type: number }
                wind_speed: { type: number }
                reduced_velocities: { type: array, items: { type: number } }
                heave_amplitudes: { type: array, items: { type: number } }
                pitch_amplitudes: { type: array, items: { type: number } }
                points_per_cycle: { type: integer }
                cycles: { type: integer }
      responses:
        "200": { description: Train body, content: { application/json: { schema: { $ref: "#/components/schemas/TrainRequest" } } } }
        "400": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
  /reference/flat-plate/derivatives:
    post:
      summary: Theodorsen flat-plate derivatives
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [reduced_velocities]
              properties:
                reduced_velocities: { type: array, items: { type: number, minimum: 0.01, maximum: 1000 }, minItems: 1 }
      responses:
        "200":
          description: Derivative table
          content:
            application/json: { schema: { $ref: "#/components/schemas/DerivativesResponse" } }
            text/csv: { schema: { type: string } }
        "400": { $ref: "#/components/responses/Problem" }
        "415": { $ref: "#/components/responses/Problem" }
        "422": { $ref: "#/components/responses/Problem" }
  /jobs:
    get:
      summary: Recent jobs, newest first
      responses:
        "200":
          description: Jobs
          content:
            application/json:
              schema:
                type: object
                required: [jobs]
                properties:
                  jobs: { type: array, items: { $ref: "#/components/schemas/Job" } }
  /jobs/{job}:
    parameters:
      - { name: job, in: path, required: true, schema: { type: string } }
    get:
      summary: One job
      responses:
        "200": { description: Job, content: { application/json: { schema: { $ref: "#/components/schemas/Job" } } } }
        "404": { $ref: "#/components/responses/Problem" }
    delete:
      summary: Cancel a job
      security: [{ bearer: [] }, {}]
      responses:
        "200": { description: Cancellation requested, content: { application/json: { schema: { $ref: "#/components/schemas/Job" } } } }
        "401": { $ref: "#/components/responses/Problem" }
        "404": { $ref: "#/components/responses/Problem" }
components:
  securitySchemes:
    bearer: { type: http, scheme: bearer }
  parameters:
    ModelId:
      name: id
      in: path
      required: true
      schema: { type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$" }
    Prefer:
      name: Prefer
      in: header
      required: false
      description: "`respond-async` runs the request as a job (202 + Location: /jobs/{job})."
      schema: { type: string }
  responses:
    Problem:
      description: Problem details (RFC 9457)
      content:
        application/problem+json: { schema: { $ref: "#/components/schemas/Problem" } }
    Accepted:
      description: Running as a job
      headers:
        Location: { schema: { type: string }, description: "/jobs/{job}" }
      content:
        application/json: { schema: { $ref: "#/components/schemas/Job" } }
  schemas:
    Problem:
      type: object
      required: [type, title, status, detail]
      properties:
        type: { type: string }
        title: { type: string }
        status: { type: integer }
        detail: { type: string }
        errors:
          type: array
          items:
            type: object
            required: [pointer, detail]
            properties:
              pointer: { type: string, description: JSON pointer into the request body }
              detail: { type: string }
    Readiness:
      type: object
      properties:
        ready: { type: boolean }
        models: { type: integer }
        skipped: { type: array, items: { type: object, properties: { file: { type: string }, reason: { type: string } } } }
    Section:
      type: object
      required: [width, air_density]
      properties:
        width: { type: number, minimum: 0, exclusiveMinimum: true, maximum: 1000, description: "Chord width B (m)" }
        air_density: { type: number, minimum: 0, exclusiveMinimum: true, maximum: 100, description: "rho (kg/m^3)" }
        description: { type: string, nullable: true }
    Record:
      type: object
      required: [motion, wind_speed, dt, displacement]
      description: "Exactly one force pair: lift + moment (N/m, N m/m) or cl + cm."
      properties:
        motion: { type: string, enum: [heave, pitch] }
        wind_speed: { type: number, minimum: 0, exclusiveMinimum: true, maximum: 1000, description: "U (m/s)" }
        dt: { type: number, minimum: 1.0e-9, maximum: 1000, description: "Sampling interval (s)" }
        displacement: { type: array, items: { type: number }, minItems: 16 }
        velocity: { type: array, items: { type: number } }
        acceleration: { type: array, items: { type: number } }
        lift: { type: array, items: { type: number } }
        moment: { type: array, items: { type: number } }
        cl: { type: array, items: { type: number } }
        cm: { type: array, items: { type: number } }
        frequency: { type: number }
    Training:
      type: object
      properties:
        neurons: { oneOf: [{ type: integer, minimum: 1, maximum: 5000 }, { type: string, enum: [auto] }] }
        regularization: { oneOf: [{ type: number, minimum: 0 }, { type: string, enum: [auto] }] }
        seed: { type: integer, minimum: 0 }
        folds: { type: integer, minimum: 2 }
        neuron_grid: { type: array, items: { type: integer } }
        regularization_grid: { type: array, items: { type: number } }
        points_per_cycle: { type: integer }
        cycles: { type: integer }
        skip_cycles: { type: integer }
    TrainRequest:
      type: object
      required: [section, records]
      properties:
        section: { $ref: "#/components/schemas/Section" }
        records: { type: array, items: { $ref: "#/components/schemas/Record" } }
        training: { $ref: "#/components/schemas/Training" }
    Component:
      type: object
      required: [neurons, regularization]
      properties:
        neurons: { type: integer }
        regularization: { type: number }
        validation_mse: { type: number }
    ModelSummary:
      type: object
      required: [id, version, created_at, section, components, rows, domain, training_seconds, seed]
      properties:
        id: { type: string }
        version: { type: integer }
        created_at: { type: string, format: date-time }
        section: { $ref: "#/components/schemas/Section" }
        components:
          type: object
          properties:
            cl_h: { $ref: "#/components/schemas/Component" }
            cm_h: { $ref: "#/components/schemas/Component" }
            cl_a: { $ref: "#/components/schemas/Component" }
            cm_a: { $ref: "#/components/schemas/Component" }
        selection: { type: object, description: "Per motion: grids, mean/std validation MSE, choices" }
        rows: { type: object, properties: { heave: { type: integer }, pitch: { type: integer } } }
        domain:
          type: object
          properties:
            reduced_velocity: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
            heave_amplitude: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
            pitch_amplitude: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
        training_seconds: { type: number }
        seed: { type: integer }
    Prediction:
      type: object
      required: [cl, cm, lift, moment, components, warnings]
      properties:
        cl: { type: array, items: { type: number } }
        cm: { type: array, items: { type: number } }
        lift: { type: array, items: { type: number } }
        moment: { type: array, items: { type: number } }
        components:
          type: object
          properties:
            cl_h: { type: array, items: { type: number } }
            cm_h: { type: array, items: { type: number } }
            cl_a: { type: array, items: { type: number } }
            cm_a: { type: array, items: { type: number } }
        warnings: { type: array, items: { type: string } }
    DerivativeTable:
      type: object
      required: [reduced_velocity, H1, H2, H3, H4, A1, A2, A3, A4]
      properties:
        reduced_velocity: { type: array, items: { type: number } }
        H1: { type: array, items: { type: number } }
        H2: { type: array, items: { type: number } }
        H3: { type: array, items: { type: number } }
        H4: { type: array, items: { type: number } }
        A1: { type: array, items: { type: number } }
        A2: { type: array, items: { type: number } }
        A3: { type: array, items: { type: number } }
        A4: { type: array, items: { type: number } }
    DerivativesResponse:
      allOf:
        - { $ref: "#/components/schemas/DerivativeTable" }
        - type: object
          properties:
            fit_r2: { type: object }
            warnings: { type: array, items: { type: string } }
    Structure:
      type: object
      required: [mass, inertia, heave_frequency, pitch_frequency, damping_ratio]
      properties:
        mass: { type: number, minimum: 0, exclusiveMinimum: true, description: "kg/m" }
        inertia: { type: number, minimum: 0, exclusiveMinimum: true, description: "kg m^2/m" }
        heave_frequency: { type: number, minimum: 0, exclusiveMinimum: true, description: Hz }
        pitch_frequency: { type: number, minimum: 0, exclusiveMinimum: true, description: Hz }
        damping_ratio: { type: number, minimum: 0, exclusiveMaximum: true, maximum: 1 }
        heave_damping_ratio: { type: number, nullable: true }
        pitch_damping_ratio: { type: number, nullable: true }
    FlutterRequest:
      type: object
      required: [structure]
      properties:
        model: { type: string, description: "Stored model (POST /flutter only)" }
        structure: { $ref: "#/components/schemas/Structure" }
        method: { type: string, enum: [time-domain, frequency-domain] }
        wind_speed_range: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
        tolerance: { type: number }
        section: { $ref: "#/components/schemas/Section" }
        derivatives: { $ref: "#/components/schemas/DerivativeTable" }
    FlutterResponse:
      type: object
      required: [critical_wind_speed, method, iterations, warnings, seconds]
      properties:
        critical_wind_speed: { type: number, nullable: true }
        flutter_frequency: { type: number, nullable: true }
        reduced_velocity: { type: number, nullable: true }
        method: { type: string, enum: [time-domain, frequency-domain] }
        iterations:
          type: array
          items:
            type: object
            required: [wind_speed, growth_rate, stable]
            properties:
              wind_speed: { type: number }
              growth_rate: { type: number }
              frequency: { type: number, nullable: true }
              stable: { type: boolean }
        warnings: { type: array, items: { type: string } }
        seconds: { type: number }
    Metrics:
      type: object
      required: [rms, peak, phase, correlation, r2, wavelet, magnitude]
      properties:
        rms: { type: number }
        peak: { type: number }
        phase: { type: number }
        correlation: { type: number }
        r2: { type: number }
        wavelet: { type: number }
        magnitude: { type: number }
    Job:
      type: object
      required: [id, kind, status, progress, created_at]
      properties:
        id: { type: string }
        kind: { type: string, enum: [train, flutter] }
        status: { type: string, enum: [queued, running, succeeded, failed, cancelled] }
        progress: { type: number, minimum: 0, maximum: 1 }
        created_at: { type: string, format: date-time }
        result: { type: object }
        error: { $ref: "#/components/schemas/Problem" }
