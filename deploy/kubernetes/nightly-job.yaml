# The nightly report job on Kubernetes: an Indexed Job of SHARDS workers (each runs
# `apsis nightly --shard auto/SHARDS`, its index from JOB_COMPLETION_INDEX), then one summary Job
# (`apsis nightly-summary`) once the workers have completed. All share one PostgreSQL store and
# one output volume (ReadWriteMany); the inbox volume is read only. docs/nightly.md explains the
# run. Chain the two Jobs with your scheduler (a CronJob creating the first, then the second on
# its completion, e.g. `kubectl wait --for=condition=complete job/apsis-nightly` in a step of
# your workflow).
apiVersion: batch/v1
kind: Job
metadata:
  name: apsis-nightly
spec:
  completionMode: Indexed
  completions: 8          # SHARDS: keep equal to the N of --shard auto/N below
  parallelism: 8
  backoffLimit: 16        # a killed worker is simply run again: the run is safe to repeat
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: nightly
          image: registry.example.org/apsis:latest
          command: ["apsis", "nightly", "/inbox", "-o", "/out",
                    "--db", "$(APSIS_DB)", "--shard", "auto/8", "--jobs", "2",
                    "--lock-wait", "600"]
          env:
            - name: APSIS_DB
              valueFrom:
                secretKeyRef: {name: apsis-store, key: url}  # postgresql://apsis@db/apsis
            - name: PGPASSWORD
              valueFrom:
                secretKeyRef: {name: apsis-store, key: password}
            - name: MESA_SHADER_CACHE_DIR
              value: /tmp/mesa-shader-cache
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {memory: 4Gi}
          volumeMounts:
            - {name: inbox, mountPath: /inbox, readOnly: true}
            - {name: out, mountPath: /out}
      volumes:
        - name: inbox
          persistentVolumeClaim: {claimName: apsis-inbox}
        - name: out
          persistentVolumeClaim: {claimName: apsis-out}
---
apiVersion: batch/v1
kind: Job
metadata:
  name: apsis-nightly-summary
spec:
  backoffLimit: 4
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: summary
          image: registry.example.org/apsis:latest
          command: ["apsis", "nightly-summary", "--db", "$(APSIS_DB)", "-o", "/out"]
          env:
            - name: APSIS_DB
              valueFrom:
                secretKeyRef: {name: apsis-store, key: url}
            - name: PGPASSWORD
              valueFrom:
                secretKeyRef: {name: apsis-store, key: password}
          volumeMounts:
            - {name: out, mountPath: /out}
      volumes:
        - name: out
          persistentVolumeClaim: {claimName: apsis-out}
