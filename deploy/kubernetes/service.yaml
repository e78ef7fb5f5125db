apiVersion: v1
kind: Service
metadata:
  name: aeroelm
  labels:
    app.kubernetes.io/name: aeroelm
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: aeroelm
  ports:
    - name: http
      port: 80
      targetPort: http
