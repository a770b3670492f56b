# The query servers of cmaps (docs/DEPLOY.md, "Cluster"): a Deployment of replicas that
# each serve a read-only copy of the published collection versions, behind a headless
# Service for client-side round-robin. Rendered by the overlays (small, large) and by
# deploy/k8s itself; the build Jobs are in ../build.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
labels:
  - pairs:
      app.kubernetes.io/part-of: cmaps
resources:
  - deployment.yaml
  - service.yaml
  - pdb.yaml
  - hpa.yaml
  - work-volume.yaml
# Generated ConfigMaps carry a hash of their content in their name, so a change of a
# flag or of the script rolls the Deployment out.
configMapGenerator:
  - name: cmaps-server-flags
    files:
      - server.flags
  - name: cmaps-replica-scripts
    files:
      - fetch-versions.sh
