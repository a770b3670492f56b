# Headless: DNS returns the address of every ready replica, and clients balance
# themselves (target dns:///cmaps.<namespace>.svc.cluster.local:50051 with the
# round_robin policy, docs/DEPLOY.md). A ClusterIP would pin each long-lived HTTP/2
# connection to one pod.
apiVersion: v1
kind: Service
metadata:
  name: cmaps
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: 50051
      protocol: TCP
      appProtocol: kubernetes.io/h2c
