# aeroelm replicas sharing one PostgreSQL database (AEROELM_DATABASE_URL from the Secret).
#
# Shutdown, in order (terminationGracePeriodSeconds covers all of it):
#   1. preStop sleeps 5 s, so that the endpoints controller and the gateway stop routing
#      here before the process hears anything;
#   2. SIGTERM: readiness answers 503 and the server keeps serving for
#      AEROELM_DRAIN_SECONDS (10 s), then closes its listener;
#   3. requests in flight finish (bounded by AEROELM_ANALYSIS_TIMEOUT, 40 s here).
#   5 + 10 + 40 = 55 s < 60 s. A job of the shared queue still running at the end is
#   failed by the other replicas after AEROELM_JOB_HEARTBEAT_TIMEOUT (submit it again).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: aeroelm
  labels:
    app.kubernetes.io/name: aeroelm
spec:
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: aeroelm
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: aeroelm
    spec:
      terminationGracePeriodSeconds: 60
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: aeroelm
          image: registry.example.com/aeroelm:0.1.0
          imagePullPolicy: IfNotPresent
          args: ["serve"]
          ports:
            - name: http
              containerPort: 8080
          env:
            - name: AEROELM_ADDR
              value: "0.0.0.0:8080"
            - name: AEROELM_DATABASE_URL
              valueFrom:
                secretKeyRef:
                  name: aeroelm
                  key: database-url
            - name: AEROELM_TOKEN
              valueFrom:
                secretKeyRef:
                  name: aeroelm
                  key: token
            # The pod name identifies the replica in the job table.
            - name: AEROELM_REPLICA
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            - name: AEROELM_DRAIN_SECONDS
              value: "10"
            - name: AEROELM_ANALYSIS_TIMEOUT
              value: "40s"
            - name: AEROELM_JOB_HEARTBEAT_TIMEOUT
              value: "15s"
            - name: AEROELM_JOB_RETENTION
              value: "24h"
            - name: RUST_LOG
              value: info
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 4Gi
          securityContext:
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          startupProbe:
            httpGet:
              path: /health/live
              port: http
            periodSeconds: 2
            failureThreshold: 30
          livenessProbe:
            httpGet:
              path: /health/live
              port: http
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          # 503 while loading, draining, or while the database does not answer.
          readinessProbe:
            httpGet:
              path: /health/ready
              port: http
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
