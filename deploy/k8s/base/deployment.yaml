# The query replicas. Each pod copies the published versions into its own emptyDir
# (init container fetch-versions), then serves them read-only; a new version reaches
# the replicas by a rollout: maxUnavailable 0, so old pods serve until new ones are
# ready (health SERVING once every version is loaded). The replica count is the HPA's.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: cmaps-server
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: server
spec:
  selector:
    matchLabels:
      app.kubernetes.io/name: cmaps
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: server
    spec:
      # Longer than the preStop pause (5 s) plus the server's drain (--grace_seconds=10
      # in server.flags): the kubelet's SIGKILL never cuts a drain short.
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: cmaps
              app.kubernetes.io/component: server
      initContainers:
        - name: fetch-versions
          image: cmaps:0.1.0
          command:
            - sh
            - /opt/cmaps/fetch-versions.sh
            - /work/published
            - /data
            - /etc/cmaps/server.flags
          securityContext: &container-security
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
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
            - name: data
              mountPath: /data
            - name: work
              mountPath: /work
              readOnly: true
            - name: flags
              mountPath: /etc/cmaps
              readOnly: true
            - name: scripts
              mountPath: /opt/cmaps
              readOnly: true
      containers:
        - name: server
          image: cmaps:0.1.0
          args:
            - --flagfile=/etc/cmaps/server.flags
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Native gRPC probes on grpc.health.v1 (the kubelet sends no token and no TLS;
          # the server answers health without either). The server reports NOT_SERVING
          # until every stored version is loaded, and again from SIGTERM on.
          startupProbe:
            grpc:
              port: 50051
              service: cmaps.v1.Maps
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 120
          readinessProbe:
            grpc:
              port: 50051
              service: cmaps.v1.Maps
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          lifecycle:
            # Endpoints and DNS drop a terminating pod a moment after it starts to
            # terminate; serving through that moment keeps clients off a closed port.
            preStop:
              exec:
                command:
                  - sleep
                  - "5"
          securityContext: *container-security
          resources:
            requests:
              cpu: "1"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 4Gi
          volumeMounts:
            - name: data
              mountPath: /data
            - name: flags
              mountPath: /etc/cmaps
              readOnly: true
            - name: tokens
              mountPath: /run/secrets/cmaps
              readOnly: true
      volumes:
        - name: data
          emptyDir:
            sizeLimit: 20Gi
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
            readOnly: true
        - name: flags
          configMap:
            name: cmaps-server-flags
        - name: scripts
          configMap:
            name: cmaps-replica-scripts
        # Created by the operator, never committed (docs/DEPLOY.md):
        #   kubectl create secret generic cmaps-tokens --from-file=write.token
        #     --from-file=read.token
        - name: tokens
          secret:
            secretName: cmaps-tokens
            defaultMode: 0440
