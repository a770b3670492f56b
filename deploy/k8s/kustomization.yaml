# `kubectl kustomize deploy/k8s`: the query servers (base) and the build Jobs (build)
# with their defaults, in the current namespace. For a real setup apply an overlay:
# overlays/small (one node) or overlays/large (docs/DEPLOY.md).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - base
  - build
