# The shared work volume: build inputs (/work/input), the build's stage records
# (/work/build), and the published versions (/work/published/collections/<name>/
# v<version>.cmaps) that every replica copies at start. The build Jobs write it; the
# replicas mount it read-only. ReadWriteMany (NFS, CephFS, a cloud file store) for pods
# on several nodes; the small overlay, on one node, uses ReadWriteOnce.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: cmaps-work
spec:
  accessModes:
    - ReadWriteMany
  resources:
    requests:
      storage: 100Gi
