# The sharded build (jobs.yaml), included by the overlays next to ../base; the overlays
# set the shard count and the collection name. deploy/k8s/run-build.sh runs the Jobs.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: cmaps
resources:
  - jobs.yaml
configMapGenerator:
  - name: cmaps-build-scripts
    files:
      - publish-version.sh
  - name: cmaps-build
    literals:
      - collection=default
