# A pod that mounts the work volume read-write, to put build inputs on it (docs/DEPLOY.md,
# "Building a collection"); not part of any kustomization:
#   kubectl -n cmaps apply -f deploy/k8s/loader-pod.yaml
#   kubectl -n cmaps exec cmaps-loader -- mkdir -p /work/input/shapes
#   kubectl -n cmaps cp meshes/. cmaps-loader:/work/input/shapes/
#   kubectl -n cmaps delete pod cmaps-loader
apiVersion: v1
kind: Pod
metadata:
  name: cmaps-loader
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: loader
spec:
  restartPolicy: Never
  securityContext:
    runAsNonRoot: true
    runAsUser: 10001
    runAsGroup: 10001
    fsGroup: 10001
    seccompProfile:
      type: RuntimeDefault
  containers:
    - name: loader
      image: cmaps:0.1.0
      command:
        - sleep
        - "3600"
      securityContext:
        allowPrivilegeEscalation: false
        capabilities:
          drop:
            - ALL
      resources:
        requests:
          cpu: 100m
          memory: 64Mi
        limits:
          memory: 256Mi
      volumeMounts:
        - name: work
          mountPath: /work
  volumes:
    - name: work
      persistentVolumeClaim:
        claimName: cmaps-work
