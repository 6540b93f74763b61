# Joins the shards of scripts/k8s/airride-indexed-job.yaml into /results/airride-sweep/merged
# once that Job is complete:
#
#   kubectl wait --for=condition=complete --timeout=1h job/airride-sweep
#   kubectl apply -f scripts/k8s/airride-merge-job.yaml
#
# airride merge refuses (exit 2, naming it) a missing shard and shards of another batch, and
# exits 1 when a merged run failed; either way it is not retried.
apiVersion: batch/v1
kind: Job
metadata:
  name: airride-sweep-merge
spec:
  completions: 1
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: airride
          image: registry.example.com/airride:latest
          workingDir: /airride
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              exec airride merge --out /results/airride-sweep/merged /results/airride-sweep/shards/*
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: airride-results
