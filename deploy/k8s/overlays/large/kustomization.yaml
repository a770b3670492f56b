# Many nodes: 3 to 20 replicas spread over the nodes, the work volume ReadWriteMany
# (it needs such a storage class: NFS, CephFS, a cloud file store), 32 shards per
# stage of which 16 run at once.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: cmaps
resources:
  - namespace.yaml
  - ../../base
  - ../../build
images:
  - name: cmaps
    newName: registry.example.com/cmaps
    newTag: 0.1.0
patches:
  - target:
      kind: HorizontalPodAutoscaler
      name: cmaps-server
    patch: |-
      - op: replace
        path: /spec/minReplicas
        value: 3
      - op: replace
        path: /spec/maxReplicas
        value: 20
  - target:
      kind: PersistentVolumeClaim
      name: cmaps-work
    patch: |-
      - op: replace
        path: /spec/resources/requests/storage
        value: 500Gi
  - target:
      kind: Deployment
      name: cmaps-server
    patch: |-
      - op: replace
        path: /spec/template/spec/containers/0/resources
        value:
          requests: {cpu: "2", memory: 8Gi}
          limits: {cpu: "4", memory: 16Gi}
      - op: replace
        path: /spec/template/spec/volumes/0/emptyDir/sizeLimit
        value: 100Gi
      - op: replace
        path: /spec/template/spec/topologySpreadConstraints/0/whenUnsatisfiable
        value: DoNotSchedule
  - target:
      kind: Job
      labelSelector: cmaps/sharded=true
    patch: |-
      - op: replace
        path: /spec/completions
        value: 32
      - op: replace
        path: /spec/parallelism
        value: 16
      - op: replace
        path: /spec/template/spec/containers/0/env/0
        value: {name: CMAPS_SHARDS, value: "32"}
