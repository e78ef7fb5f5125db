# An example only: create the real Secret out of band, e.g.
#   kubectl create secret generic aeroelm \
#     --from-literal=database-url='postgres://aeroelm:...@postgres:5432/aeroelm' \
#     --from-literal=token="$(openssl rand -hex 32)"
apiVersion: v1
kind: Secret
metadata:
  name: aeroelm
type: Opaque
stringData:
  database-url: postgres://aeroelm:change-me@postgres:5432/aeroelm
  token: change-me
