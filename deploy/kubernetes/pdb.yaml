# At most one replica down for voluntary disruptions (node drains, upgrades).
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: aeroelm
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: aeroelm
