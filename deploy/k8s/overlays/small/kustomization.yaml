# One node (a workstation cluster, a single VM): one or two replicas, the work volume
# ReadWriteOnce (every pod is on the node that mounts it), two shards per stage.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: cmaps
resources:
  - namespace.yaml
  - ../../base
  - ../../build
images:
  - name: cmaps
    newName: cmaps
    newTag: 0.1.0
patches:
  - target:
      kind: HorizontalPodAutoscaler
      name: cmaps-server
    patch: |-
      - op: replace
        path: /spec/minReplicas
        value: 1
      - op: replace
        path: /spec/maxReplicas
        value: 2
  - target:
      kind: PersistentVolumeClaim
      name: cmaps-work
    patch: |-
      - op: replace
        path: /spec/accessModes
        value: [ReadWriteOnce]
      - op: replace
        path: /spec/resources/requests/storage
        value: 20Gi
  - target:
      kind: Deployment
      name: cmaps-server
    patch: |-
      - op: replace
        path: /spec/template/spec/containers/0/resources
        value:
          requests: {cpu: 500m, memory: 1Gi}
          limits: {cpu: "2", memory: 2Gi}
      - op: replace
        path: /spec/template/spec/volumes/0/emptyDir/sizeLimit
        value: 5Gi
  - target:
      kind: Job
      labelSelector: cmaps/sharded=true
    patch: |-
      - op: replace
        path: /spec/completions
        value: 2
      - op: replace
        path: /spec/parallelism
        value: 2
      - op: replace
        path: /spec/template/spec/containers/0/env/0
        value: {name: CMAPS_SHARDS, value: "2"}
