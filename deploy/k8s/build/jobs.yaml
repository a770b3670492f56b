# The sharded build of one collection as Jobs over the shared work volume (docs/DEPLOY.md,
# "Building a collection"), one Job per stage of `cmaps build --list-stages`, in that
# order: an Indexed Job for each stage that shards (pod K runs shard K of
# $(CMAPS_SHARDS), K from JOB_COMPLETION_INDEX), a plain Job for each whole stage, then
# the publish Job. Each runs exactly the command that deploy/sharded-build.sh runs for
# that stage (tests/deploy checks it). All are created suspended;
# deploy/k8s/run-build.sh resumes them one after the other, in the order of their names
# (cmaps-build-NN-<stage>, NN the cmaps/stage-order label). Edit the build flags
# (before --work-dir) alike in every Job; a stage that finished is not computed again
# when its Job is re-run (the stage records in /work/build/stages).
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-01-preprocess
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: preprocess
    cmaps/stage-order: "1"
    cmaps/sharded: "true"
spec:
  suspend: true
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: preprocess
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
        - name: stage
          image: cmaps:0.1.0
          command:
            - cmaps
            - build
            - --shapes
            - /work/input/shapes
            - --out
            - /work/build/collection.cmaps
            - --work-dir
            - /work/build/stages
            - --stage
            - preprocess
            - --shards
            - '$(CMAPS_SHARDS)'
          env:
            - name: CMAPS_SHARDS
              value: "4"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-02-spectra
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: spectra
    cmaps/stage-order: "2"
    cmaps/sharded: "true"
spec:
  suspend: true
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: spectra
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
        - name: stage
          image: cmaps:0.1.0
          command:
            - cmaps
            - build
            - --shapes
            - /work/input/shapes
            - --out
            - /work/build/collection.cmaps
            - --work-dir
            - /work/build/stages
            - --stage
            - spectra
            - --shards
            - '$(CMAPS_SHARDS)'
          env:
            - name: CMAPS_SHARDS
              value: "4"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-03-initial-maps
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: initial_maps
    cmaps/stage-order: "3"
    cmaps/sharded: "true"
spec:
  suspend: true
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: initial_maps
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
        - name: stage
          image: cmaps:0.1.0
          command:
            - cmaps
            - build
            - --shapes
            - /work/input/shapes
            - --out
            - /work/build/collection.cmaps
            - --work-dir
            - /work/build/stages
            - --stage
            - initial_maps
            - --shards
            - '$(CMAPS_SHARDS)'
          env:
            - name: CMAPS_SHARDS
              value: "4"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
            limits:
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-04-maps
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: maps
    cmaps/stage-order: "4"
    cmaps/sharded: "false"
spec:
  suspend: true
  completions: 1
  parallelism: 1
  backoffLimit: 4
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: maps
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
        - name: stage
          image: cmaps:0.1.0
          command:
            - cmaps
            - build
            - --shapes
            - /work/input/shapes
            - --out
            - /work/build/collection.cmaps
            - --work-dir
            - /work/build/stages
            - --stage
            - maps
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 8Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
---
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-05-assemble
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: assemble
    cmaps/stage-order: "5"
    cmaps/sharded: "false"
spec:
  suspend: true
  completions: 1
  parallelism: 1
  backoffLimit: 4
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: assemble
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
        - name: stage
          image: cmaps:0.1.0
          command:
            - cmaps
            - build
            - --shapes
            - /work/input/shapes
            - --out
            - /work/build/collection.cmaps
            - --work-dir
            - /work/build/stages
            - --stage
            - assemble
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 8Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
---
# Not a cmaps stage: checks the snapshot that assemble wrote (cmaps stats reads it whole
# and verifies its checksums), publishes it as the next version of the collection under
# /work/published, and clears /work/build for the next build. Then run-build.sh rolls
# the query replicas out so that they fetch it.
apiVersion: batch/v1
kind: Job
metadata:
  name: cmaps-build-06-publish
  labels:
    app.kubernetes.io/name: cmaps
    app.kubernetes.io/component: build
    cmaps/stage: publish
    cmaps/stage-order: "6"
    cmaps/sharded: "false"
spec:
  suspend: true
  completions: 1
  parallelism: 1
  backoffLimit: 2
  template:
    metadata:
      labels:
        app.kubernetes.io/name: cmaps
        app.kubernetes.io/component: build
        cmaps/stage: publish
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
        - name: publish
          image: cmaps:0.1.0
          command:
            - sh
            - /opt/cmaps/publish-version.sh
            - /work/build/collection.cmaps
            - /work/published
            - $(CMAPS_COLLECTION)
            - /work/build
          env:
            - name: CMAPS_COLLECTION
              valueFrom:
                configMapKeyRef:
                  name: cmaps-build
                  key: collection
          resources:
            requests:
              cpu: 100m
              memory: 512Mi
            limits:
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          volumeMounts:
            - name: work
              mountPath: /work
            - name: scripts
              mountPath: /opt/cmaps
              readOnly: true
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cmaps-work
        - name: scripts
          configMap:
            name: cmaps-build-scripts
