# Replicas follow CPU (lookups and dense maps are CPU-bound; needs metrics-server). The
# Deployment sets no replica count of its own, so an apply never undoes the scaling.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: cmaps-server
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: cmaps-server
  minReplicas: 2
  maxReplicas: 6
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      # A new replica copies every version in before it is ready: do not shed
      # replicas on a short lull.
      stabilizationWindowSeconds: 300
