# Trainings and flutter searches are CPU-bound and taken from the shared queue by any
# replica with a free worker, so CPU is the signal: more replicas, more capacity.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: aeroelm
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: aeroelm
  minReplicas: 2
  maxReplicas: 8
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      # A replica removed mid-training loses the job: scale down slowly.
      stabilizationWindowSeconds: 600
      policies:
        - type: Pods
          value: 1
          periodSeconds: 300
