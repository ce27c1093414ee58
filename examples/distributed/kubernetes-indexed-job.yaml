# A Kubernetes Indexed Job that runs a valo suite as 4 shards, each pod its own
# JOB_COMPLETION_INDEX (0..3) and --shard auto reading it with VALO_SHARD_COUNT, all sharing one
# reference cache and one results volume (ReadWriteMany, e.g. NFS), then a Job that merges them
# (docs/suite.md, "Shards on a CI fleet"). kubectl apply -f this file; the merge Job waits for the
# shards to finish. The image is any Debian 12 image with valo installed (scripts/install-deps.sh,
# cmake --install) and its data/ at /opt/valo/data.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: valo-shared
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 50Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: valo-shards
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: valo
          image: registry.example.com/valo:latest
          env:
            - name: VALO_SHARD_COUNT
              value: "4"
            - name: SUITE
              value: /opt/valo/data/suites/default.json
          command:
            - sh
            - -c
            - |
              status=0
              valo suite "$SUITE" -o "/shared/results/shard-$JOB_COMPLETION_INDEX" --shard auto --cache /shared/cache -q || status=$?
              test "$status" -le 1
          volumeMounts:
            - name: shared
              mountPath: /shared
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: valo-shared
---
apiVersion: batch/v1
kind: Job
metadata:
  name: valo-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      initContainers:
        - name: wait-for-shards
          image: bitnami/kubectl:latest
          command: [kubectl, wait, --for=condition=complete, --timeout=24h, job/valo-shards]
      containers:
        - name: merge
          image: registry.example.com/valo:latest
          command:
            - sh
            - -c
            - valo merge /shared/results/shard-* -o /shared/results/all
          volumeMounts:
            - name: shared
              mountPath: /shared
      volumes:
        - name: shared
          persistentVolumeClaim:
            claimName: valo-shared
