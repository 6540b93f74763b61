# An airride sweep as a Kubernetes Indexed Job: pod K-1 of N runs shard K/N of the batch into
# /results/airride-sweep/shards/K on a shared volume; then scripts/k8s/airride-merge-job.yaml
# joins the shards (see scripts/k8s/README.md).
#
#   kubectl apply -f scripts/k8s/airride-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=1h job/airride-sweep
#   kubectl apply -f scripts/k8s/airride-merge-job.yaml
#
# N appears three times and must stay equal: completions, parallelism (or less) and the /N of
# --shard. The image must hold the airride binary on PATH and the repository's scenarios/,
# vehicles/ and urdf/ under /airride (the working directory).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: airride-results
spec:
  # Every pod writes its own shard folder and the merge job reads them all: the volume must be
  # mountable by several pods at once (ReadWriteMany: NFS, CephFS, EFS, Filestore, ...).
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: airride-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  # A failed run makes airride batch exit 1 (2: bad input): running the shard again gives the
  # same result, so the Job fails at once. A pod evicted or preempted is retried.
  backoffLimit: 3
  podFailurePolicy:
    rules:
      - action: FailJob
        onExitCodes:
          containerName: airride
          operator: In
          values: [1, 2]
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: airride
          image: registry.example.com/airride:latest
          workingDir: /airride
          env:
            # The threads of each shard: the CPUs requested below.
            - name: CPUS
              valueFrom:
                resourceFieldRef:
                  containerName: airride
                  resource: requests.cpu
                  divisor: "1"
          # JOB_COMPLETION_INDEX (0..N-1) is set by Kubernetes in Indexed mode.
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              shard=$((JOB_COMPLETION_INDEX+1))
              exec airride batch scenarios/paper-chicane.toml --valves multichamber \
                --sweep controller.t1_n=200,300,400 --sweep controller.t2_n=100,150 \
                --shard "$((JOB_COMPLETION_INDEX+1))/4" --jobs "$CPUS" \
                --out "/results/airride-sweep/shards/$shard"
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 2Gi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: airride-results
